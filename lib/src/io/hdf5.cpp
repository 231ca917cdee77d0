#include "io/hdf5.hpp"

#include <cassert>
#include <cstdlib>
#include <algorithm>
#include <cstring>
#include <iterator>
#include <filesystem>
#include <functional>

#include "soty/core/error.hpp"
#include "soty/io/files.hpp"

namespace soty::io::h5 {
namespace {

herr_t CollectError(unsigned /*n*/, const H5E_error2_t* err, void* data) {
  auto* messages = static_cast<std::vector<std::string>*>(data);
  std::string m = err->desc ? err->desc : "";
  if (m.empty() && err->func_name) m = err->func_name;
  if (!m.empty()) messages->push_back(std::move(m));
  return 0;
}

std::string ShapeText(std::span<const hsize_t> dims) {
  std::string s = "[";
  for (std::size_t i = 0; i < dims.size(); ++i) {
    if (i) s += ", ";
    s += std::to_string(dims[i]);
  }
  return s + "]";
}

std::string ExpectedShapeText(std::span<const long long> shape) {
  std::string s = "[";
  std::size_t i = 0;
  for (long long e : shape) {
    if (i++) s += ", ";
    s += e < 0 ? std::string("*") : std::to_string(e);
  }
  return s + "]";
}

// A short description of a stored type for messages: "int64", "float32", "string", ...
std::string DescribeType(hid_t type) {
  const H5T_class_t cls = H5Tget_class(type);
  const std::size_t size = H5Tget_size(type);
  switch (cls) {
    case H5T_INTEGER:
      return std::string(H5Tget_sign(type) == H5T_SGN_NONE ? "uint" : "int") +
             std::to_string(8 * size);
    case H5T_FLOAT: return "float" + std::to_string(8 * size);
    case H5T_STRING: return "string";
    case H5T_COMPOUND: return "compound";
    case H5T_ENUM: return "enum";
    case H5T_ARRAY: return "array";
    case H5T_VLEN: return "vlen";
    case H5T_OPAQUE: return "opaque";
    case H5T_BITFIELD: return "bitfield";
    case H5T_REFERENCE: return "reference";
    default: return "unknown type";
  }
}

// True if values of the stored type fit in `want` without loss of range.
bool TypeFits(hid_t stored, const TypeInfo& want) {
  const H5T_class_t cls = H5Tget_class(stored);
  if (cls != want.cls) return false;
  const std::size_t size = H5Tget_size(stored);
  if (cls == H5T_FLOAT) return size <= want.size;
  const bool stored_signed = H5Tget_sign(stored) != H5T_SGN_NONE;
  if (stored_signed == want.is_signed) return size <= want.size;
  return !stored_signed && want.is_signed && size < want.size;
}

void CheckTypeOf(hid_t object_type, const TypeInfo& want, const std::string& file,
                 const std::string& field) {
  if (!TypeFits(object_type, want)) {
    throw DataError(file, field,
                    "wrong type: stored as " + DescribeType(object_type) + ", expected " +
                        want.name);
  }
}

DatatypeHandle VariableStringType(H5T_cset_t cset, const std::string& file,
                                  const std::string& field) {
  DatatypeHandle t(Check(H5Tcopy(H5T_C_S1), file, field, "cannot make a string type"));
  CheckStatus(H5Tset_size(t.get(), H5T_VARIABLE), file, field, "cannot make a string type");
  CheckStatus(H5Tset_cset(t.get(), cset), file, field, "cannot make a string type");
  return t;
}

// Reads `n` strings of stored type `stored` through `read(memory_type, buffer)`.
std::vector<std::string> ReadStringValues(hid_t stored, hid_t space, std::size_t n,
                                          const std::string& file, const std::string& field,
                                          const std::function<herr_t(hid_t, void*)>& read) {
  if (H5Tget_class(stored) != H5T_STRING) {
    throw DataError(file, field, "wrong type: stored as " + DescribeType(stored) +
                                     ", expected string");
  }
  std::vector<std::string> out;
  if (n == 0) return out;
  const std::size_t width = std::max<std::size_t>(H5Tget_size(stored), sizeof(char*));
  if (n > Object::kMaxReadBytes / width) {
    throw DataError(file, field, "wrong shape: more than " +
                                     std::to_string(Object::kMaxReadBytes >> 20) +
                                     " MiB of strings (a damaged file?)");
  }
  out.reserve(n);
  const H5T_cset_t cset = H5Tget_cset(stored);
  if (H5Tis_variable_str(stored) > 0) {
    DatatypeHandle mem = VariableStringType(cset, file, field);
    std::vector<char*> ptrs(n, nullptr);
    CheckStatus(read(mem.get(), ptrs.data()), file, field, "cannot read strings");
    for (char* p : ptrs) out.emplace_back(p ? p : "");
    H5Dvlen_reclaim(mem.get(), space, H5P_DEFAULT, ptrs.data());
  } else {
    const std::size_t size = H5Tget_size(stored);
    DatatypeHandle mem(Check(H5Tcopy(stored), file, field, "cannot copy a string type"));
    std::vector<char> buf(size * n);
    CheckStatus(read(mem.get(), buf.data()), file, field, "cannot read strings");
    const bool space_pad = H5Tget_strpad(stored) == H5T_STR_SPACEPAD;
    for (std::size_t i = 0; i < n; ++i) {
      const char* begin = buf.data() + i * size;
      std::size_t len = strnlen(begin, size);
      if (space_pad) {
        while (len > 0 && begin[len - 1] == ' ') --len;
      }
      out.emplace_back(begin, len);
    }
  }
  return out;
}

std::size_t NumPoints(hid_t space, const std::string& file, const std::string& field) {
  const hssize_t n = H5Sget_simple_extent_npoints(space);
  if (n < 0) throw DataError(file, field, "cannot read the shape: " + TakeErrorMessage());
  return static_cast<std::size_t>(n);
}

int Rank(hid_t space, const std::string& file, const std::string& field) {
  return CheckStatus(H5Sget_simple_extent_ndims(space), file, field, "cannot read the shape");
}

PropListHandle AccessList(const std::string& path) {
  PropListHandle fapl(Check(H5Pcreate(H5P_FILE_ACCESS), path, "", "cannot open"));
  CheckStatus(H5Pset_libver_bounds(fapl.get(), H5F_LIBVER_V110, H5F_LIBVER_V110), path, "",
              "cannot set the format bounds");
  // Lock where the file system supports it; do not fail where it does not (NFS, ...).
  CheckStatus(H5Pset_file_locking(fapl.get(), true, true), path, "", "cannot set locking");
  return fapl;
}

}  // namespace

void SilenceErrors() {
  thread_local bool silenced = false;
  if (!silenced) {
    H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
    silenced = true;
  }
}

std::string TakeErrorMessage() {
  std::vector<std::string> messages;
  H5Ewalk2(H5E_DEFAULT, H5E_WALK_DOWNWARD, &CollectError, &messages);
  H5Eclear2(H5E_DEFAULT);
  // The file drivers report OS failures as "..., errno = 28, error message = '...', ...":
  // give the OS reason alone ("No space left on device"), not the dump.
  for (auto it = messages.rbegin(); it != messages.rend(); ++it) {
    const std::size_t at = it->find("errno = ");
    if (at == std::string::npos) continue;
    const int e = std::atoi(it->c_str() + at + 8);
    if (e > 0) return std::strerror(e);
  }
  if (messages.empty()) return "HDF5 error";
  if (messages.size() == 1 || messages.front() == messages.back()) return messages.front();
  return messages.front() + " (" + messages.back() + ")";
}

hid_t Check(hid_t id, const std::string& file, std::string_view field, std::string_view what) {
  if (id < 0) throw DataError(file, std::string(field), std::string(what) + ": " +
                                                             TakeErrorMessage());
  return id;
}

int CheckStatus(int status, const std::string& file, std::string_view field,
                std::string_view what) {
  if (status < 0) throw DataError(file, std::string(field), std::string(what) + ": " +
                                                                 TakeErrorMessage());
  return status;
}

// ---------------------------------------------------------------------------------------------
// Object

std::string Object::ChildPath(std::string_view name) const {
  if (path_.empty() || path_ == "/") return "/" + std::string(name);
  return path_ + "/" + std::string(name);
}

std::string Object::AttributeField(std::string_view name) const {
  return (path_.empty() ? std::string("/") : path_) + "@" + std::string(name);
}

bool Object::Has(std::string_view name) const {
  SilenceErrors();
  // H5Lexists needs every intermediate link to exist: walk the path one part at a time.
  std::string prefix;
  std::size_t start = 0;
  while (start <= name.size()) {
    const std::size_t slash = name.find('/', start);
    const std::string_view part =
        name.substr(start, slash == std::string_view::npos ? std::string_view::npos
                                                           : slash - start);
    if (!part.empty()) {
      prefix += prefix.empty() ? std::string(part) : "/" + std::string(part);
      const htri_t e = H5Lexists(id(), prefix.c_str(), H5P_DEFAULT);
      if (e < 0) {
        TakeErrorMessage();
        return false;
      }
      if (e == 0) return false;
    }
    if (slash == std::string_view::npos) break;
    start = slash + 1;
  }
  return !prefix.empty();
}

Object Object::CreateGroup(std::string_view name) const {
  SilenceErrors();
  const std::string field = ChildPath(name);
  PropListHandle gcpl(Check(H5Pcreate(H5P_GROUP_CREATE), file_, field, "cannot create group"));
  CheckStatus(H5Pset_obj_track_times(gcpl.get(), false), file_, field, "cannot create group");
  const hid_t g = Check(H5Gcreate2(id(), std::string(name).c_str(), H5P_DEFAULT, gcpl.get(),
                                   H5P_DEFAULT),
                        file_, field, "cannot create group");
  return Object(g, file_, field);
}

Object Object::Open(std::string_view name) const {
  SilenceErrors();
  const std::string field = ChildPath(name);
  if (!Has(name)) throw DataError(file_, field, "missing");
  const hid_t o = Check(H5Oopen(id(), std::string(name).c_str(), H5P_DEFAULT), file_, field,
                        "cannot open");
  return Object(o, file_, field);
}

Object Object::CreateDataset(std::string_view name, hid_t file_type,
                             std::span<const hsize_t> dims, const DatasetOptions& options) const {
  SilenceErrors();
  const std::string field = ChildPath(name);
  const char* what = "cannot create dataset";
  assert(options.max_dims.empty() || options.max_dims.size() == dims.size());
  DataspaceHandle space(
      dims.empty()
          ? Check(H5Screate(H5S_SCALAR), file_, field, what)
          : Check(H5Screate_simple(static_cast<int>(dims.size()), dims.data(),
                                   options.max_dims.empty() ? nullptr : options.max_dims.data()),
                  file_, field, what));
  PropListHandle dcpl(Check(H5Pcreate(H5P_DATASET_CREATE), file_, field, what));
  CheckStatus(H5Pset_obj_track_times(dcpl.get(), false), file_, field, what);
  if (!options.chunk.empty()) {
    CheckStatus(H5Pset_chunk(dcpl.get(), static_cast<int>(options.chunk.size()),
                             options.chunk.data()),
                file_, field, what);
    if (options.shuffle) CheckStatus(H5Pset_shuffle(dcpl.get()), file_, field, what);
    if (options.deflate > 0) {
      CheckStatus(H5Pset_deflate(dcpl.get(), static_cast<unsigned>(options.deflate)), file_,
                  field, what);
    }
    // A defined (zero) fill value written at allocation: the unused rows of the last chunk
    // hold zeros, never stale memory, so the bytes are reproducible.
    if (H5Tget_class(file_type) != H5T_STRING) {
      std::vector<unsigned char> zeros(H5Tget_size(file_type), 0);
      CheckStatus(H5Pset_fill_value(dcpl.get(), file_type, zeros.data()), file_, field, what);
    }
    CheckStatus(H5Pset_fill_time(dcpl.get(), H5D_FILL_TIME_ALLOC), file_, field, what);
  } else if (H5Tdetect_class(file_type, H5T_VLEN) <= 0 && H5Tis_variable_str(file_type) <= 0) {
    // Written whole right after creation: no fill needed (HDF5 refuses "never" for VL types).
    CheckStatus(H5Pset_fill_time(dcpl.get(), H5D_FILL_TIME_NEVER), file_, field, what);
  }
  const hid_t d = Check(H5Dcreate2(id(), std::string(name).c_str(), file_type, space.get(),
                                   H5P_DEFAULT, dcpl.get(), H5P_DEFAULT),
                        file_, field, what);
  return Object(d, file_, field);
}

std::vector<hsize_t> Object::Shape() const {
  SilenceErrors();
  DataspaceHandle space(Check(H5Dget_space(id()), file_, path_, "cannot read the shape"));
  const int rank = Rank(space.get(), file_, path_);
  std::vector<hsize_t> dims(static_cast<std::size_t>(rank));
  if (rank > 0) {
    CheckStatus(H5Sget_simple_extent_dims(space.get(), dims.data(), nullptr), file_, path_,
                "cannot read the shape");
  }
  return dims;
}

void Object::WriteAll(hid_t memory_type, const void* data) const {
  SilenceErrors();
  CheckStatus(H5Dwrite(id(), memory_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data), file_, path_,
              "cannot write");
}

void Object::AppendRows(hid_t memory_type, const void* data, hsize_t old_rows,
                        hsize_t new_rows) const {
  SilenceErrors();
  if (new_rows == 0) return;
  const char* what = "cannot append";
  std::vector<hsize_t> dims = Shape();
  assert(!dims.empty());
  dims[0] = old_rows + new_rows;
  CheckStatus(H5Dset_extent(id(), dims.data()), file_, path_, what);
  DataspaceHandle file_space(Check(H5Dget_space(id()), file_, path_, what));
  std::vector<hsize_t> start(dims.size(), 0);
  std::vector<hsize_t> count = dims;
  start[0] = old_rows;
  count[0] = new_rows;
  CheckStatus(H5Sselect_hyperslab(file_space.get(), H5S_SELECT_SET, start.data(), nullptr,
                                  count.data(), nullptr),
              file_, path_, what);
  DataspaceHandle mem_space(Check(
      H5Screate_simple(static_cast<int>(count.size()), count.data(), nullptr), file_, path_,
      what));
  CheckStatus(H5Dwrite(id(), memory_type, mem_space.get(), file_space.get(), H5P_DEFAULT, data),
              file_, path_, what);
}

void Object::SetRows(hsize_t rows) const {
  SilenceErrors();
  std::vector<hsize_t> dims = Shape();
  assert(!dims.empty());
  dims[0] = rows;
  CheckStatus(H5Dset_extent(id(), dims.data()), file_, path_, "cannot append");
}

void Object::WriteChunk(std::span<const hsize_t> offset, std::uint32_t filter_mask,
                        const void* data, std::size_t bytes) const {
  SilenceErrors();
  CheckStatus(H5Dwrite_chunk(id(), H5P_DEFAULT, filter_mask, offset.data(), bytes, data), file_,
              path_, "cannot append");
}

void Object::ReadAll(hid_t memory_type, void* data) const {
  SilenceErrors();
  CheckStatus(H5Dread(id(), memory_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data), file_, path_,
              "cannot read");
}

void Object::CheckType(const TypeInfo& type) const {
  SilenceErrors();
  DatatypeHandle t(Check(H5Dget_type(id()), file_, path_, "cannot read the type"));
  CheckTypeOf(t.get(), type, file_, path_);
}

std::vector<hsize_t> Object::CheckShape(std::span<const long long> shape) const {
  const std::vector<hsize_t> dims = Shape();
  bool ok = dims.size() == shape.size();
  std::size_t i = 0;
  for (long long e : shape) {
    if (ok && e >= 0 && dims[i] != static_cast<hsize_t>(e)) ok = false;
    ++i;
  }
  if (!ok) {
    throw DataError(file_, path_, "wrong shape: " + ShapeText(dims) + ", expected " +
                                      ExpectedShapeText(shape));
  }
  return dims;
}

// --- attributes ------------------------------------------------------------------------------

bool Object::HasAttribute(std::string_view name) const {
  SilenceErrors();
  const htri_t e = H5Aexists(id(), std::string(name).c_str());
  if (e < 0) {
    TakeErrorMessage();
    return false;
  }
  return e > 0;
}

void Object::WriteAttributeRaw(std::string_view name, const TypeInfo& type, const void* data,
                               std::span<const hsize_t> dims) const {
  SilenceErrors();
  const std::string field = AttributeField(name);
  const std::string n(name);
  const char* what = "cannot write attribute";
  if (HasAttribute(name)) CheckStatus(H5Adelete(id(), n.c_str()), file_, field, what);
  DataspaceHandle space(
      dims.empty() ? Check(H5Screate(H5S_SCALAR), file_, field, what)
                   : Check(H5Screate_simple(static_cast<int>(dims.size()), dims.data(), nullptr),
                           file_, field, what));
  AttributeHandle attr(Check(H5Acreate2(id(), n.c_str(), type.file, space.get(), H5P_DEFAULT,
                                        H5P_DEFAULT),
                             file_, field, what));
  CheckStatus(H5Awrite(attr.get(), type.memory, data), file_, field, what);
}

namespace {
// A variable-length UTF-8 string attribute: scalar, or 1-D of shape [n].
void WriteStringAttr(hid_t id, const std::string& file, const std::string& field,
                     const std::string& name, const std::vector<std::string>& values,
                     bool scalar) {
  const char* what = "cannot write attribute";
  const htri_t exists = H5Aexists(id, name.c_str());
  CheckStatus(exists, file, field, what);
  if (exists > 0) CheckStatus(H5Adelete(id, name.c_str()), file, field, what);
  DatatypeHandle type = VariableStringType(H5T_CSET_UTF8, file, field);
  const hsize_t count = values.size();
  DataspaceHandle space(scalar ? Check(H5Screate(H5S_SCALAR), file, field, what)
                               : Check(H5Screate_simple(1, &count, nullptr), file, field, what));
  AttributeHandle attr(Check(
      H5Acreate2(id, name.c_str(), type.get(), space.get(), H5P_DEFAULT, H5P_DEFAULT), file,
      field, what));
  std::vector<const char*> ptrs;
  ptrs.reserve(values.size());
  for (const std::string& s : values) ptrs.push_back(s.c_str());
  if (!ptrs.empty()) CheckStatus(H5Awrite(attr.get(), type.get(), ptrs.data()), file, field, what);
}
}  // namespace

void Object::WriteAttribute(std::string_view name, std::string_view value) const {
  SilenceErrors();
  WriteStringAttr(id(), file_, AttributeField(name), std::string(name), {std::string(value)},
                  true);
}

void Object::WriteStringsAttribute(std::string_view name,
                                   const std::vector<std::string>& values) const {
  SilenceErrors();
  WriteStringAttr(id(), file_, AttributeField(name), std::string(name), values, false);
}

void Object::ReadAttributeRaw(std::string_view name, const TypeInfo& type, void* data,
                              long long count) const {
  SilenceErrors();
  const std::string field = AttributeField(name);
  if (!HasAttribute(name)) throw DataError(file_, field, "missing");
  AttributeHandle attr(Check(H5Aopen(id(), std::string(name).c_str(), H5P_DEFAULT), file_,
                             field, "cannot open attribute"));
  DatatypeHandle t(Check(H5Aget_type(attr.get()), file_, field, "cannot read the type"));
  CheckTypeOf(t.get(), type, file_, field);
  DataspaceHandle space(Check(H5Aget_space(attr.get()), file_, field, "cannot read the shape"));
  const std::size_t n = NumPoints(space.get(), file_, field);
  const std::size_t want = count < 0 ? 1 : static_cast<std::size_t>(count);
  if (n != want || Rank(space.get(), file_, field) > 1) {
    throw DataError(file_, field, "wrong shape: " + std::to_string(n) + " values, expected " +
                                      std::to_string(want));
  }
  if (n > 0) CheckStatus(H5Aread(attr.get(), type.memory, data), file_, field, "cannot read");
}

std::size_t Object::AttributeSize(std::string_view name, const TypeInfo& type) const {
  SilenceErrors();
  const std::string field = AttributeField(name);
  if (!HasAttribute(name)) throw DataError(file_, field, "missing");
  AttributeHandle attr(Check(H5Aopen(id(), std::string(name).c_str(), H5P_DEFAULT), file_,
                             field, "cannot open attribute"));
  DatatypeHandle t(Check(H5Aget_type(attr.get()), file_, field, "cannot read the type"));
  CheckTypeOf(t.get(), type, file_, field);
  DataspaceHandle space(Check(H5Aget_space(attr.get()), file_, field, "cannot read the shape"));
  if (Rank(space.get(), file_, field) > 1) throw DataError(file_, field, "wrong shape: not 1-D");
  return NumPoints(space.get(), file_, field);
}

std::string Object::ReadStringAttribute(std::string_view name) const {
  std::vector<std::string> v = ReadStringsAttribute(name);
  if (v.size() != 1) {
    throw DataError(file_, AttributeField(name),
                    "wrong shape: " + std::to_string(v.size()) + " strings, expected 1");
  }
  return v.front();
}

std::vector<std::string> Object::ReadStringsAttribute(std::string_view name) const {
  SilenceErrors();
  const std::string field = AttributeField(name);
  if (!HasAttribute(name)) throw DataError(file_, field, "missing");
  AttributeHandle attr(Check(H5Aopen(id(), std::string(name).c_str(), H5P_DEFAULT), file_,
                             field, "cannot open attribute"));
  DatatypeHandle t(Check(H5Aget_type(attr.get()), file_, field, "cannot read the type"));
  DataspaceHandle space(Check(H5Aget_space(attr.get()), file_, field, "cannot read the shape"));
  if (Rank(space.get(), file_, field) > 1) throw DataError(file_, field, "wrong shape: not 1-D");
  const std::size_t n = NumPoints(space.get(), file_, field);
  const hid_t a = attr.get();
  return ReadStringValues(t.get(), space.get(), n, file_, field,
                          [a](hid_t mem, void* buf) { return H5Aread(a, mem, buf); });
}

// --- string datasets -------------------------------------------------------------------------

Object Object::WriteStrings(std::string_view name, const std::vector<std::string>& values) const {
  SilenceErrors();
  const std::string field = ChildPath(name);
  DatatypeHandle type = VariableStringType(H5T_CSET_UTF8, file_, field);
  const hsize_t n = values.size();
  Object d = CreateDataset(name, type.get(), std::span<const hsize_t>(&n, 1));
  std::vector<const char*> ptrs;
  ptrs.reserve(values.size());
  for (const std::string& s : values) ptrs.push_back(s.c_str());
  if (!ptrs.empty()) d.WriteAll(type.get(), ptrs.data());
  return d;
}

std::vector<std::string> Object::ReadStrings(std::string_view name, long long expected) const {
  SilenceErrors();
  Object d = Open(name);
  const std::vector<hsize_t> dims = d.CheckShape({expected});
  DatatypeHandle t(Check(H5Dget_type(d.id()), file_, d.path(), "cannot read the type"));
  DataspaceHandle space(Check(H5Dget_space(d.id()), file_, d.path(), "cannot read the shape"));
  const hid_t did = d.id();
  return ReadStringValues(t.get(), space.get(), static_cast<std::size_t>(dims[0]), file_,
                          d.path(), [did](hid_t mem, void* buf) {
                            return H5Dread(did, mem, H5S_ALL, H5S_ALL, H5P_DEFAULT, buf);
                          });
}

void Object::RefuseSize() const {
  throw DataError(file_, path_,
                  "wrong shape: more than " + std::to_string(kMaxReadBytes >> 20) +
                      " MiB of values (a damaged file?)");
}

// ---------------------------------------------------------------------------------------------
// File

File File::Create(const std::string& path, const CreateOptions& options) {
  SilenceErrors();
  const char* what = "cannot create the file";
  std::error_code ec;
  if (!options.overwrite && std::filesystem::exists(path, ec)) {
    throw DataError(path, "", "already exists (refusing to overwrite)");
  }
  PropListHandle fcpl(Check(H5Pcreate(H5P_FILE_CREATE), path, "", what));
  CheckStatus(H5Pset_obj_track_times(fcpl.get(), false), path, "", what);
  PropListHandle fapl = AccessList(path);
  File f;
  f.path_ = path;
  f.file_.reset(Check(H5Fcreate(path.c_str(), options.overwrite ? H5F_ACC_TRUNC : H5F_ACC_EXCL,
                                fcpl.get(), fapl.get()),
                      path, "", what));
  f.root_ = Object(Check(H5Oopen(f.file_.get(), "/", H5P_DEFAULT), path, "/", what), path, "/");
  return f;
}

File File::OpenRead(const std::string& path, bool swmr, std::string_view what) {
  SilenceErrors();
  RequireInputFile(path, what);
  const htri_t is_hdf5 = H5Fis_hdf5(path.c_str());
  if (is_hdf5 == 0) {
    throw DataError(path, "",
                    what.empty() ? std::string("not an HDF5 file")
                                 : "not an HDF5 file, so not a " + std::string(what));
  }
  CheckStatus(is_hdf5, path, "", "cannot open (not a readable HDF5 file)");
  PropListHandle fapl = AccessList(path);
  File f;
  f.path_ = path;
  hid_t id = H5I_INVALID_HID;
  if (swmr) {
    id = H5Fopen(path.c_str(), H5F_ACC_RDONLY | H5F_ACC_SWMR_READ, fapl.get());
    if (id < 0) TakeErrorMessage();
  }
  if (id < 0) id = H5Fopen(path.c_str(), H5F_ACC_RDONLY, fapl.get());
  f.file_.reset(Check(id, path, "", "cannot open (damaged or truncated HDF5 file?)"));
  f.root_ = Object(Check(H5Oopen(f.file_.get(), "/", H5P_DEFAULT), path, "/", "cannot open"),
                   path, "/");
  return f;
}

void File::Flush() const {
  SilenceErrors();
  CheckStatus(H5Fflush(id(), H5F_SCOPE_GLOBAL), path_, "", "cannot flush");
}

void File::StartSwmrWrite() const {
  SilenceErrors();
  CheckStatus(H5Fstart_swmr_write(id()), path_, "", "cannot start SWMR writing");
}

void File::Close() {
  SilenceErrors();
  const bool root_ok = root_.Close();
  const bool file_ok = file_.Close();
  if (!root_ok || !file_ok) throw DataError(path_, "", "cannot close: " + TakeErrorMessage());
}

void File::CloseQuietly() {
  SilenceErrors();
  root_.Close();
  file_.Close();
  H5Eclear2(H5E_DEFAULT);
}

}  // namespace soty::io::h5

namespace soty::io::h5 {

void File::ClearWriterMarks(const std::string& path) {
  SilenceErrors();
  RequireInputFile(path, "HDF5 file");
  PropListHandle fapl = AccessList(path);
  // A file marked "open for SWMR writing" by a dead writer opens again in SWMR-write mode,
  // and closing it cleanly clears the marks.
  hid_t id = H5Fopen(path.c_str(), H5F_ACC_RDWR | H5F_ACC_SWMR_WRITE, fapl.get());
  if (id < 0) {
    TakeErrorMessage();
    // Otherwise ask the library to clear the status flags on open, as h5clear -s does (the
    // property exists in the file-access class of HDF5 1.10 and later).
    hbool_t clear = true;
    if (H5Pexist(fapl.get(), "clear_status_flags") > 0) {
      H5Pset(fapl.get(), "clear_status_flags", &clear);
    }
    id = H5Fopen(path.c_str(), H5F_ACC_RDWR, fapl.get());
  }
  FileHandle f(Check(id, path, "", "cannot open for repair"));
  if (!f.Close()) throw DataError(path, "", "cannot close after repair: " + TakeErrorMessage());
}

}  // namespace soty::io::h5

namespace soty::io::h5 {

File File::OpenImage(std::span<const std::uint8_t> image, const std::string& name) {
  SilenceErrors();
  // The HDF5 signature check first: the library is not asked to parse what is no HDF5 file.
  static constexpr std::uint8_t kSignature[8] = {0x89, 'H', 'D', 'F', '\r', '\n', 0x1a, '\n'};
  if (image.size() < sizeof kSignature ||
      !std::equal(std::begin(kSignature), std::end(kSignature), image.begin())) {
    throw DataError(name, "", "not an HDF5 file");
  }
  PropListHandle fapl = AccessList(name);
  CheckStatus(H5Pset_fapl_core(fapl.get(), 1 << 16, false), name, "", "cannot open");
  CheckStatus(H5Pset_file_image(fapl.get(), const_cast<std::uint8_t*>(image.data()), image.size()),
              name, "", "cannot open");
  File f;
  f.path_ = name;
  f.file_.reset(Check(H5Fopen(name.c_str(), H5F_ACC_RDONLY, fapl.get()), name, "",
                      "cannot open (damaged or truncated HDF5 file?)"));
  f.root_ = Object(Check(H5Oopen(f.file_.get(), "/", H5P_DEFAULT), name, "/", "cannot open"),
                   name, "/");
  return f;
}

}  // namespace soty::io::h5
