#pragma once
// Shared by the match host's integration tests (host_test.cpp, host_game_test.cpp): child
// processes with a timeout, free loopback ports, the test fixture.
#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <stdlib.h>
#include <sys/wait.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <nlohmann/json.hpp>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include "soty/host/serial.hpp"
#include "soty/io/gamelog.hpp"
#include "soty/link/command.hpp"
#include "soty/net/firasim.hpp"
#include "soty/net/udp.hpp"
#include "soty/net/vssref.hpp"

namespace {

namespace fs = std::filesystem;
using namespace std::chrono_literals;

// A child process with its output in files; killed in the destructor if still running.
class Process {
 public:
  Process(const std::vector<std::string>& args, const fs::path& log) {
    pid_ = fork();
    if (pid_ == 0) {
      const int fd = open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
      dup2(fd, 1);
      dup2(fd, 2);
      std::vector<char*> argv;
      for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
      argv.push_back(nullptr);
      execv(argv[0], argv.data());
      _exit(127);
    }
  }
  ~Process() {
    if (pid_ > 0 && !done_) {
      kill(pid_, SIGKILL);
      waitpid(pid_, nullptr, 0);
    }
  }
  void Signal(int sig) { kill(pid_, sig); }
  // The exit code, or -1 if it had to be killed after `timeout`.
  int Wait(std::chrono::seconds timeout) {
    const auto end = std::chrono::steady_clock::now() + timeout;
    int status = 0;
    while (std::chrono::steady_clock::now() < end) {
      if (waitpid(pid_, &status, WNOHANG) == pid_) {
        done_ = true;
        return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
      }
      std::this_thread::sleep_for(20ms);
    }
    kill(pid_, SIGKILL);
    waitpid(pid_, &status, 0);
    done_ = true;
    return -1;
  }

 private:
  pid_t pid_ = -1;
  bool done_ = false;
};

[[maybe_unused]] std::uint16_t FreePort() {
  soty::net::UdpSocket s = soty::net::UdpSocket::Listen({"127.0.0.1", 0});
  return s.local_port();
}

std::string Local(std::uint16_t port) {
  return "127.0.0.1:" + std::to_string(port);
}

std::string Slurp(const fs::path& p) {
  std::ifstream in(p);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

nlohmann::json ReadJson(const fs::path& p) {
  return nlohmann::json::parse(Slurp(p));
}

[[maybe_unused]] std::vector<std::string> Lines(const fs::path& p) {
  std::ifstream in(p);
  std::vector<std::string> lines;
  for (std::string l; std::getline(in, l);) lines.push_back(l);
  return lines;
}

// The last line of a program's output that is a JSON object (serve's and the host's
// summaries).
[[maybe_unused]] nlohmann::json LastJson(const fs::path& p) {
  const std::vector<std::string> lines = Lines(p);
  for (auto it = lines.rbegin(); it != lines.rend(); ++it)
    if (!it->empty() && it->front() == '{') return nlohmann::json::parse(*it);
  ADD_FAILURE() << "no JSON line in " << p << ":\n" << Slurp(p);
  return {};
}

const std::string kPlay = SOTY_BIN_DIR "/soty-play";

class Host : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("soty_host_test_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override {
    if (!HasFailure()) fs::remove_all(dir_);
  }
  fs::path dir_;
};

}  // namespace
