// ChunkEncoder against HDF5's own filters: the chunks soty writes directly (GameLogWriter) must
// be the bytes HDF5's shuffle and deflate filters would store, decodable by any HDF5 reader.
#include "io/chunk_encoder.hpp"

#include <gtest/gtest.h>
#include <zlib.h>

#include <cmath>
#include <cstring>
#include <random>
#include <vector>

#include "io/hdf5.hpp"
#include "io_test_util.hpp"

namespace soty::io {
namespace {

using soty::test::TempDir;

std::vector<std::uint8_t> Bytes(const std::vector<double>& v) {
  std::vector<std::uint8_t> b(v.size() * sizeof(double));
  std::memcpy(b.data(), v.data(), b.size());
  return b;
}

// A smooth track (compresses) or noise (does not), rows x 3 doubles.
std::vector<double> Track(std::size_t rows, bool noise, std::uint32_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<double> v;
  for (std::size_t i = 0; i < rows; ++i) {
    const double t = static_cast<double>(i) / 60.0;
    v.push_back(noise ? u(rng) : 0.5 * std::sin(t));
    v.push_back(noise ? u(rng) : 0.3 * std::cos(t));
    v.push_back(noise ? u(rng) : 0.0);
  }
  return v;
}

// Doubles with random bit patterns (finite): nothing for deflate to find.
std::vector<double> RandomBits(std::size_t rows, std::uint32_t seed) {
  std::mt19937_64 rng(seed);
  std::vector<double> v;
  while (v.size() < rows * 3) {
    const std::uint64_t bits = rng();
    double d;
    std::memcpy(&d, &bits, sizeof d);
    if (std::isfinite(d)) v.push_back(d);
  }
  return v;
}

TEST(ChunkEncoder, ShuffleIsHdf5sBytePlanes) {
  const std::vector<std::uint8_t> raw = {1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13};
  std::vector<std::uint8_t> out(raw.size());
  ShuffleBytes(raw, 4, out);  // three elements of 4 bytes, one byte left over
  EXPECT_EQ(out, (std::vector<std::uint8_t>{1, 5, 9, 2, 6, 10, 3, 7, 11, 4, 8, 12, 13}));
  std::vector<std::uint8_t> d(16);
  for (std::size_t i = 0; i < d.size(); ++i) d[i] = static_cast<std::uint8_t>(i);
  std::vector<std::uint8_t> s(16);
  ShuffleBytes(d, 8, s);
  EXPECT_EQ(s, (std::vector<std::uint8_t>{0, 8, 1, 9, 2, 10, 3, 11, 4, 12, 5, 13, 6, 14, 7, 15}));
}

TEST(ChunkEncoder, InflatesBackToTheShuffledInput) {
  ChunkEncoder enc(1);
  for (bool noise : {false, true}) {
    const std::vector<std::uint8_t> raw = Bytes(noise ? RandomBits(1024, 7) : Track(1024, true, 7));
    const ChunkEncoder::Encoded e = enc.Encode(raw, 8);
    std::vector<std::uint8_t> shuffled(raw.size());
    ShuffleBytes(raw, 8, shuffled);
    EXPECT_EQ(e.filter_mask, 0u);
    // Random bits come out longer than they went in: HDF5 stores them so too.
    if (noise) {
      EXPECT_GT(e.bytes.size(), raw.size());
    } else {
      EXPECT_LT(e.bytes.size(), raw.size());
    }
    std::vector<std::uint8_t> back(raw.size());
    uLongf n = back.size();
    ASSERT_EQ(uncompress(back.data(), &n, e.bytes.data(), e.bytes.size()), Z_OK);
    EXPECT_EQ(n, raw.size());
    EXPECT_EQ(back, shuffled);
  }
  ChunkEncoder none(0);
  const std::vector<std::uint8_t> raw = Bytes(Track(10, false, 1));
  const ChunkEncoder::Encoded e = none.Encode(raw, 8);
  EXPECT_EQ(e.filter_mask, 0u);
  EXPECT_EQ(std::vector<std::uint8_t>(e.bytes.begin(), e.bytes.end()), raw);
}

// The same rows written through HDF5's pipeline and directly: the stored chunks (read raw with
// H5Dread_chunk) and their filter masks are the same, and reading decodes the same values.
TEST(ChunkEncoder, StoresWhatHdf5sFiltersStore) {
  TempDir dir;
  const std::string p = dir.Path("c.h5");
  const hsize_t rows = 256, dims[] = {0, 3};
  h5::DatasetOptions o;
  o.chunk = {rows, 3};
  o.max_dims = {H5S_UNLIMITED, 3};
  o.deflate = 1;
  o.shuffle = true;
  const std::vector<double> a = Track(rows, false, 3), b = Track(rows, true, 4),
                            r = RandomBits(rows, 5);
  {
    h5::File f = h5::File::Create(p);
    const h5::Object pipe = f.root().CreateDataset("pipe", H5T_IEEE_F64LE, dims, o);
    const h5::Object direct = f.root().CreateDataset("direct", H5T_IEEE_F64LE, dims, o);
    pipe.AppendRows(H5T_NATIVE_DOUBLE, a.data(), 0, rows);
    pipe.AppendRows(H5T_NATIVE_DOUBLE, b.data(), rows, rows);
    pipe.AppendRows(H5T_NATIVE_DOUBLE, r.data(), 2 * rows, rows);
    ChunkEncoder enc(1);
    direct.SetRows(3 * rows);
    for (int c = 0; c < 3; ++c) {
      const std::vector<std::uint8_t> raw = Bytes(c == 0 ? a : c == 1 ? b : r);
      const ChunkEncoder::Encoded e = enc.Encode(raw, 8);
      const hsize_t offset[] = {c * rows, 0};
      direct.WriteChunk(offset, e.filter_mask, e.bytes.data(), e.bytes.size());
    }
  }
  h5::File f = h5::File::OpenRead(p, false, "test");
  const h5::Object pipe = f.root().Open("pipe"), direct = f.root().Open("direct");
  for (hsize_t c = 0; c < 3; ++c) {
    const hsize_t offset[] = {c * rows, 0};
    hsize_t np = 0, nd = 0;
    ASSERT_GE(H5Dget_chunk_storage_size(pipe.id(), offset, &np), 0);
    ASSERT_GE(H5Dget_chunk_storage_size(direct.id(), offset, &nd), 0);
    ASSERT_EQ(np, nd) << "chunk " << c;
    std::vector<std::uint8_t> bp(np), bd(nd);
    std::uint32_t mp = 9, md = 9;
    ASSERT_GE(H5Dread_chunk(pipe.id(), H5P_DEFAULT, offset, &mp, bp.data()), 0);
    ASSERT_GE(H5Dread_chunk(direct.id(), H5P_DEFAULT, offset, &md, bd.data()), 0);
    EXPECT_EQ(mp, md) << "chunk " << c;
    if (c == 2) {
      EXPECT_GT(nd, rows * 3 * sizeof(double))
          << "random bits: longer than raw, as HDF5 stores them";
    }
    EXPECT_EQ(bp, bd) << "chunk " << c;
  }
  std::vector<double> back(3 * rows * 3);
  direct.ReadAll(H5T_NATIVE_DOUBLE, back.data());
  std::vector<double> all = a;
  all.insert(all.end(), b.begin(), b.end());
  all.insert(all.end(), r.begin(), r.end());
  EXPECT_EQ(std::memcmp(all.data(), back.data(), all.size() * sizeof(double)), 0);
}

}  // namespace
}  // namespace soty::io
