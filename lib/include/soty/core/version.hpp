#pragma once
namespace soty {
inline constexpr const char* kVersion = "0.1.0";
}
