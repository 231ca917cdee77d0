#pragma once
// RAII wrappers and typed helpers over the HDF5 C API, used by every soty file format.
// Private to the io module (and its tests): no public header includes <hdf5.h>.
//
// Error policy: HDF5's own error printing is turned off (per thread: the error stack of a
// thread-safe HDF5 is thread-local), and every failed HDF5 call becomes a soty::DataError whose
// file() is the HDF5 file's path and whose field() is the dataset or attribute path inside it
// ("/ball", "/@version" for an attribute of the root, "/X@feature_names" for one of /X).
// Determinism: every object is created with time tracking off and files with fixed format
// bounds, so the same calls in the same order give the same bytes.
#include <hdf5.h>

#include <cstdint>
#include <initializer_list>
#include <span>
#include <string>
#include <string_view>
#include <type_traits>
#include <utility>
#include <vector>

namespace soty::io::h5 {

/// Turns HDF5's automatic error printing off for the calling thread. Cheap after the first call
/// in a thread; every function here calls it.
void SilenceErrors();
/// The calling thread's HDF5 error stack as one line ("outer (innermost detail)"); clears it.
std::string TakeErrorMessage();

/// Owns one HDF5 identifier and closes it with `CloseFn`.
template <herr_t (*CloseFn)(hid_t)>
class Handle {
 public:
  Handle() = default;
  explicit Handle(hid_t id) : id_(id) {}
  ~Handle() { reset(); }
  Handle(Handle&& other) noexcept : id_(std::exchange(other.id_, H5I_INVALID_HID)) {}
  Handle& operator=(Handle&& other) noexcept {
    if (this != &other) {
      reset();
      id_ = std::exchange(other.id_, H5I_INVALID_HID);
    }
    return *this;
  }
  Handle(const Handle&) = delete;
  Handle& operator=(const Handle&) = delete;

  hid_t get() const { return id_; }
  bool valid() const { return id_ >= 0; }
  explicit operator bool() const { return valid(); }
  hid_t release() { return std::exchange(id_, H5I_INVALID_HID); }
  /// Closes the held id (ignoring errors) and takes `id`.
  void reset(hid_t id = H5I_INVALID_HID) {
    if (id_ >= 0) CloseFn(id_);
    id_ = id;
  }
  /// Closes the held id and reports whether HDF5 closed it cleanly.
  bool Close() {
    if (id_ < 0) return true;
    const herr_t status = CloseFn(std::exchange(id_, H5I_INVALID_HID));
    return status >= 0;
  }

 private:
  hid_t id_ = H5I_INVALID_HID;
};

using FileHandle = Handle<&H5Fclose>;
using ObjectHandle = Handle<&H5Oclose>;  ///< a group or a dataset
using GroupHandle = Handle<&H5Gclose>;
using DatasetHandle = Handle<&H5Dclose>;
using DataspaceHandle = Handle<&H5Sclose>;
using DatatypeHandle = Handle<&H5Tclose>;
using PropListHandle = Handle<&H5Pclose>;
using AttributeHandle = Handle<&H5Aclose>;

/// Throws DataError(file, field, what + ": " + HDF5's message) when id < 0; returns id.
hid_t Check(hid_t id, const std::string& file, std::string_view field, std::string_view what);
/// The same for herr_t / htri_t results (< 0 is a failure).
int CheckStatus(int status, const std::string& file, std::string_view field, std::string_view what);

/// An element type: its in-memory (native) type and the little-endian type used in files.
struct TypeInfo {
  hid_t memory;      ///< predefined native type, never closed
  hid_t file;        ///< predefined standard type, never closed
  H5T_class_t cls;   ///< H5T_INTEGER or H5T_FLOAT
  bool is_signed;    ///< integers only
  std::size_t size;  ///< bytes
  const char* name;  ///< for messages: "int8", "float64", ...
};
template <class T>
TypeInfo TypeOf() {
  if constexpr (std::is_same_v<T, double>) {
    return {H5T_NATIVE_DOUBLE, H5T_IEEE_F64LE, H5T_FLOAT, true, 8, "float64"};
  } else if constexpr (std::is_same_v<T, float>) {
    return {H5T_NATIVE_FLOAT, H5T_IEEE_F32LE, H5T_FLOAT, true, 4, "float32"};
  } else if constexpr (std::is_same_v<T, std::int8_t>) {
    return {H5T_NATIVE_INT8, H5T_STD_I8LE, H5T_INTEGER, true, 1, "int8"};
  } else if constexpr (std::is_same_v<T, std::uint8_t>) {
    return {H5T_NATIVE_UINT8, H5T_STD_U8LE, H5T_INTEGER, false, 1, "uint8"};
  } else if constexpr (std::is_same_v<T, std::int32_t>) {
    return {H5T_NATIVE_INT32, H5T_STD_I32LE, H5T_INTEGER, true, 4, "int32"};
  } else if constexpr (std::is_same_v<T, std::uint32_t>) {
    return {H5T_NATIVE_UINT32, H5T_STD_U32LE, H5T_INTEGER, false, 4, "uint32"};
  } else if constexpr (std::is_same_v<T, std::int64_t>) {
    return {H5T_NATIVE_INT64, H5T_STD_I64LE, H5T_INTEGER, true, 8, "int64"};
  } else if constexpr (std::is_same_v<T, std::uint64_t>) {
    return {H5T_NATIVE_UINT64, H5T_STD_U64LE, H5T_INTEGER, false, 8, "uint64"};
  } else {
    static_assert(!std::is_same_v<T, T>,
                  "unsupported HDF5 element type");  // dependent: fails only here
  }
}

/// Storage of a new dataset.
struct DatasetOptions {
  std::vector<hsize_t> chunk;     ///< chunk shape; empty = contiguous (or chosen when extendible)
  std::vector<hsize_t> max_dims;  ///< empty = fixed; H5S_UNLIMITED allowed (needs chunking)
  int deflate = 0;                ///< gzip level 0-9 (0 = none); needs chunking
  bool shuffle = false;           ///< byte shuffle before deflate
};

/// A file's root group, a group or a dataset, with the file path and its own path for messages.
class Object {
 public:
  Object() = default;
  Object(hid_t id, std::string file, std::string path)
      : handle_(id), file_(std::move(file)), path_(std::move(path)) {}

  hid_t id() const { return handle_.get(); }
  const std::string& file() const { return file_; }
  const std::string& path() const { return path_; }  ///< "/" or "/group/dataset"
  /// Path of a child: "/" + "x" -> "/x"; "/a" + "x" -> "/a/x".
  std::string ChildPath(std::string_view name) const;
  /// Field name of an attribute of this object: "/@version", "/X@feature_names".
  std::string AttributeField(std::string_view name) const;
  bool Close() { return handle_.Close(); }

  // --- children -----------------------------------------------------------------------------
  /// True if a link `name` exists below this group.
  bool Has(std::string_view name) const;
  /// Creates a group (time tracking off).
  Object CreateGroup(std::string_view name) const;
  /// Opens a group or dataset; DataError "missing" if absent.
  Object Open(std::string_view name) const;
  /// Creates a dataset of element type `file_type` (time tracking off, fill never written).
  Object CreateDataset(std::string_view name, hid_t file_type, std::span<const hsize_t> dims,
                       const DatasetOptions& options = {}) const;

  // --- this object as a dataset -------------------------------------------------------------
  /// Current shape of this dataset.
  std::vector<hsize_t> Shape() const;
  /// Writes the whole dataset from `data` of in-memory type `memory_type`.
  void WriteAll(hid_t memory_type, const void* data) const;
  /// Grows dimension 0 from `old_rows` to `old_rows + new_rows` and writes those rows
  /// (row = the product of the other dimensions) from `data`. Needs an extendible dataset.
  void AppendRows(hid_t memory_type, const void* data, hsize_t old_rows, hsize_t new_rows) const;
  /// Sets dimension 0 to `rows` (an extendible dataset; the other dimensions stay).
  void SetRows(hsize_t rows) const;
  /// Stores one chunk's bytes as they are, already through the dataset's filters (HDF5's
  /// direct chunk write): `offset` is the chunk's first element (a multiple of the chunk
  /// shape, inside the current shape), `filter_mask` has bit i set where filter i was skipped.
  void WriteChunk(std::span<const hsize_t> offset, std::uint32_t filter_mask, const void* data,
                  std::size_t bytes) const;
  /// Reads the whole dataset as `memory_type` into `data` (sized by the caller).
  void ReadAll(hid_t memory_type, void* data) const;
  /// Checks this dataset's element type against `type` (same class; integers must fit);
  /// DataError "wrong type" otherwise.
  void CheckType(const TypeInfo& type) const;

  // --- attributes of this object ------------------------------------------------------------
  bool HasAttribute(std::string_view name) const;
  void WriteAttributeRaw(std::string_view name, const TypeInfo& type, const void* data,
                         std::span<const hsize_t> dims) const;  ///< dims empty = scalar
  template <class T>
  void WriteAttribute(std::string_view name, T value) const {
    WriteAttributeRaw(name, TypeOf<T>(), &value, {});
  }
  template <class T>
  void WriteArrayAttribute(std::string_view name, std::span<const T> values) const {
    const hsize_t n = values.size();
    WriteAttributeRaw(name, TypeOf<T>(), values.data(), std::span<const hsize_t>(&n, 1));
  }
  void WriteAttribute(std::string_view name, std::string_view value) const;
  void WriteAttribute(std::string_view name, const char* value) const {
    WriteAttribute(name, std::string_view(value));
  }
  void WriteAttribute(std::string_view name, const std::string& value) const {
    WriteAttribute(name, std::string_view(value));
  }
  /// A 1-D attribute of variable-length UTF-8 strings. shape = [n]
  void WriteStringsAttribute(std::string_view name, const std::vector<std::string>& values) const;

  /// Reads a numeric attribute into `data`: `count` elements expected (-1: scalar or [1]).
  void ReadAttributeRaw(std::string_view name, const TypeInfo& type, void* data,
                        long long count) const;
  /// Number of elements of attribute `name` (1 for a scalar); checks its type.
  std::size_t AttributeSize(std::string_view name, const TypeInfo& type) const;
  template <class T>
  T ReadAttribute(std::string_view name) const {
    T value{};
    ReadAttributeRaw(name, TypeOf<T>(), &value, -1);
    return value;
  }
  /// A 1-D numeric attribute. shape = [n]
  template <class T>
  std::vector<T> ReadArrayAttribute(std::string_view name) const {
    std::vector<T> values(AttributeSize(name, TypeOf<T>()));
    ReadAttributeRaw(name, TypeOf<T>(), values.data(), static_cast<long long>(values.size()));
    return values;
  }
  /// A string attribute, fixed or variable length.
  std::string ReadStringAttribute(std::string_view name) const;
  /// A 1-D string attribute (or a scalar one, read as one element). shape = [n]
  std::vector<std::string> ReadStringsAttribute(std::string_view name) const;

  // --- whole datasets as children of this group ---------------------------------------------
  /// Writes a dataset of shape `dims` (product = data.size()) from row-major `data`.
  template <class T>
  Object WriteDataset(std::string_view name, std::span<const T> data,
                      std::initializer_list<hsize_t> dims,
                      const DatasetOptions& options = {}) const {
    Object d = CreateDataset(name, TypeOf<T>().file,
                             std::span<const hsize_t>(dims.begin(), dims.size()), options);
    if (!data.empty()) d.WriteAll(TypeOf<T>().memory, data.data());
    return d;
  }
  /// Reads a numeric dataset after checking its type and shape. `shape` gives the expected
  /// extent of every dimension, -1 for any; the actual shape goes to *dims if given.
  template <class T>
  std::vector<T> ReadDataset(std::string_view name, std::initializer_list<long long> shape,
                             std::vector<hsize_t>* dims = nullptr) const {
    return ReadDataset<T>(name, std::span<const long long>(shape.begin(), shape.size()), dims);
  }
  /// The same with the shape as a span (a shape made at run time).
  template <class T>
  std::vector<T> ReadDataset(std::string_view name, std::span<const long long> shape,
                             std::vector<hsize_t>* dims = nullptr) const {
    Object d = Open(name);
    d.CheckType(TypeOf<T>());
    const std::vector<hsize_t> actual = d.CheckShape(shape);
    std::size_t n = 1;
    for (hsize_t e : actual) {
      // A damaged or hostile file can claim any extent: refuse more than kMaxReadBytes
      // before allocating (and before the product overflows).
      if (e > 0 && n > kMaxReadBytes / sizeof(T) / static_cast<std::size_t>(e)) d.RefuseSize();
      n *= static_cast<std::size_t>(e);
    }
    std::vector<T> values(n);
    if (n > 0) d.ReadAll(TypeOf<T>().memory, values.data());
    if (dims) *dims = actual;
    return values;
  }
  /// Writes a 1-D dataset of variable-length UTF-8 strings. shape = [n]
  Object WriteStrings(std::string_view name, const std::vector<std::string>& values) const;
  /// Reads a 1-D string dataset (fixed or variable length); `expected` elements or -1 for any.
  std::vector<std::string> ReadStrings(std::string_view name, long long expected = -1) const;

  /// The most one dataset read may take: bytes (far above any real log or dataset).
  static constexpr std::size_t kMaxReadBytes = std::size_t{1} << 30;
  /// Throws DataError(file, path, "wrong shape: more than kMaxReadBytes").
  [[noreturn]] void RefuseSize() const;

  /// Checks this dataset's shape against `shape` (-1 = any extent); returns the actual shape.
  std::vector<hsize_t> CheckShape(std::initializer_list<long long> shape) const {
    return CheckShape(std::span<const long long>(shape.begin(), shape.size()));
  }
  std::vector<hsize_t> CheckShape(std::span<const long long> shape) const;

 private:
  ObjectHandle handle_;
  std::string file_;
  std::string path_;
};

/// How to create a file.
struct CreateOptions {
  bool overwrite = false;  ///< replace an existing file; otherwise an existing file is an error
};

/// An open HDF5 file; root() is its root group.
class File {
 public:
  File() = default;
  /// Creates `path` with the HDF5 1.10 format (needed for SWMR), time tracking off.
  static File Create(const std::string& path, const CreateOptions& options = {});
  /// Opens `path` read-only. DataError if it does not exist, is no readable regular file
  /// (io::RequireInputFile), is not HDF5, or is damaged (truncated); `what` names the
  /// expected kind of file in those messages ("game log"). With `swmr`, a log still being
  /// written (or left by a crashed writer) opens too; files that cannot be opened that way
  /// are retried without it.
  static File OpenRead(const std::string& path, bool swmr = false, std::string_view what = {});
  /// Opens an HDF5 file image held in memory (the bytes of a whole file), read-only, with the
  /// core driver; the bytes are copied. `name` stands for the file in messages.
  static File OpenImage(std::span<const std::uint8_t> image, const std::string& name);
  /// Clears the superblock's "open for writing" marks that a writer killed in SWMR-write mode
  /// leaves (what `h5clear -s` does), so that tools without SWMR (h5py, h5dump) open the file.
  /// Opens it read-write in SWMR-write mode and closes it. DataError on failure.
  static void ClearWriterMarks(const std::string& path);

  const std::string& path() const { return path_; }
  hid_t id() const { return file_.get(); }
  const Object& root() const { return root_; }
  bool is_open() const { return file_.valid(); }
  /// Writes everything buffered to the file (H5Fflush).
  void Flush() const;
  /// Enters SWMR-write mode (all objects must exist by now).
  void StartSwmrWrite() const;
  /// Closes the root and the file; DataError if HDF5 reports a failure.
  void Close();
  /// Closes without reporting errors (destructors, error paths).
  void CloseQuietly();

 private:
  std::string path_;
  FileHandle file_;
  Object root_;
};

}  // namespace soty::io::h5
