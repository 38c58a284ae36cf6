#include "models/model_file.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <bit>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <fstream>

#include "engine/plugin/decant_files.hpp"

namespace decant {
namespace {

static_assert(std::endian::native == std::endian::little || std::endian::native == std::endian::big);

template <class T>
void append_little_endian(std::string& out, T value) {
  unsigned char bytes[sizeof(T)];
  std::memcpy(bytes, &value, sizeof(T));
  if constexpr (std::endian::native == std::endian::big)
    for (std::size_t i = 0; i < sizeof(T) / 2; ++i) std::swap(bytes[i], bytes[sizeof(T) - 1 - i]);
  out.append(reinterpret_cast<const char*>(bytes), sizeof(T));
}

template <class T>
T load_little_endian(const char* data) {
  unsigned char bytes[sizeof(T)];
  std::memcpy(bytes, data, sizeof(T));
  if constexpr (std::endian::native == std::endian::big)
    for (std::size_t i = 0; i < sizeof(T) / 2; ++i) std::swap(bytes[i], bytes[sizeof(T) - 1 - i]);
  T value;
  std::memcpy(&value, bytes, sizeof(T));
  return value;
}

std::string system_error(const std::string& what) { return what + ": " + std::strerror(errno); }

}  // namespace

std::string_view model_file_kind_name(ModelFileKind kind) {
  switch (kind) {
    case ModelFileKind::RandomForest: return "random_forest";
    case ModelFileKind::GaussianProcess: return "gaussian_process";
    case ModelFileKind::ColumnModel: return "column_model";
    case ModelFileKind::RandomForestEffect: return "random_forest_effect_model";
    case ModelFileKind::GaussianProcessMde: return "gaussian_process_mde";
  }
  return "unknown";
}

void ByteWriter::u32(std::uint32_t v) { append_little_endian(bytes_, v); }
void ByteWriter::u64(std::uint64_t v) { append_little_endian(bytes_, v); }
void ByteWriter::f32(float v) { append_little_endian(bytes_, std::bit_cast<std::uint32_t>(v)); }
void ByteWriter::f64(double v) { append_little_endian(bytes_, std::bit_cast<std::uint64_t>(v)); }
void ByteWriter::string(std::string_view s) {
  u64(s.size());
  bytes_.append(s);
}
void ByteWriter::f64_array(const double* values, std::size_t count) {
  if constexpr (std::endian::native == std::endian::little) {
    raw(values, count * sizeof(double));
  } else {
    for (std::size_t i = 0; i < count; ++i) f64(values[i]);
  }
}

void ByteReader::fail(const char* field, const std::string& what) const {
  throw ModelFileError(source_ + ": " + field + ": " + what);
}

void ByteReader::need(const char* field, std::size_t size) const {
  if (size > remaining())
    fail(field, "the file ends early (truncated: " + std::to_string(size) + " bytes needed, " +
                    std::to_string(remaining()) + " left)");
}

std::uint8_t ByteReader::u8(const char* field) {
  need(field, 1);
  return static_cast<std::uint8_t>(bytes_[offset_++]);
}

std::uint32_t ByteReader::u32(const char* field) {
  need(field, 4);
  const auto v = load_little_endian<std::uint32_t>(bytes_.data() + offset_);
  offset_ += 4;
  return v;
}

std::uint64_t ByteReader::u64(const char* field) {
  need(field, 8);
  const auto v = load_little_endian<std::uint64_t>(bytes_.data() + offset_);
  offset_ += 8;
  return v;
}

float ByteReader::f32(const char* field) { return std::bit_cast<float>(u32(field)); }
double ByteReader::f64(const char* field) { return std::bit_cast<double>(u64(field)); }

double ByteReader::finite_f64(const char* field) {
  const double v = f64(field);
  if (!std::isfinite(v)) fail(field, "not a finite number");
  return v;
}

std::string ByteReader::string(const char* field, std::size_t max_length) {
  const std::size_t length = count(field, 1);
  if (length > max_length) fail(field, "string of " + std::to_string(length) + " bytes is too long");
  std::string s(bytes_.substr(offset_, length));
  offset_ += length;
  return s;
}

std::size_t ByteReader::count(const char* field, std::size_t element_size, std::size_t min) {
  const std::uint64_t n = u64(field);
  if (n < min) fail(field, "count " + std::to_string(n) + " is below the minimum " + std::to_string(min));
  if (element_size > 0 && n > remaining() / element_size)
    fail(field, "count " + std::to_string(n) + " does not fit in the " + std::to_string(remaining()) +
                    " bytes left (truncated or corrupted)");
  return static_cast<std::size_t>(n);
}

std::vector<double> ByteReader::f64_array(const char* field, std::size_t n) {
  if (n > remaining() / sizeof(double))
    fail(field, std::to_string(n) + " values do not fit in the " + std::to_string(remaining()) + " bytes left");
  std::vector<double> values(n);
  for (auto& v : values) v = finite_f64(field);
  return values;
}

void ByteReader::expect_end() {
  if (remaining() != 0) fail("payload", std::to_string(remaining()) + " unexpected bytes after the model");
}

void write_model_file(const std::string& path, ModelFileKind kind, const std::string& payload) {
  std::string file;
  file.reserve(kModelFileHeaderSize + payload.size() + kModelFileChecksumSize);
  file.append(kModelFileMagic, sizeof kModelFileMagic);
  append_little_endian(file, kModelFileVersion);
  append_little_endian(file, static_cast<std::uint32_t>(kind));
  append_little_endian(file, static_cast<std::uint64_t>(payload.size()));
  file.append(payload);
  append_little_endian(file, fnv1a64(file));
  try {
    sdk::write_file_atomically(path, file);
  } catch (const std::runtime_error& e) {
    throw ModelFileError(e.what());
  }
}

ModelFileContents parse_model_file(std::string_view file, const std::string& source) {
  if (file.size() < kModelFileHeaderSize + kModelFileChecksumSize)
    throw ModelFileError(source + ": not a decant model file (only " + std::to_string(file.size()) +
                         " bytes; truncated or empty)");
  if (std::memcmp(file.data(), kModelFileMagic, sizeof kModelFileMagic) != 0)
    throw ModelFileError(source + ": not a decant model file (bad magic)");
  const auto version = load_little_endian<std::uint32_t>(file.data() + 8);
  if (version != kModelFileVersion)
    throw ModelFileError(source + ": format version " + std::to_string(version) + ", but this build reads version " +
                         std::to_string(kModelFileVersion));
  const auto kind = static_cast<ModelFileKind>(load_little_endian<std::uint32_t>(file.data() + 12));
  if (model_file_kind_name(kind) == "unknown")
    throw ModelFileError(source + ": unknown model kind " + std::to_string(static_cast<std::uint32_t>(kind)));
  // The announced length is checked against the bytes actually there before it is used.
  const auto payload_length = load_little_endian<std::uint64_t>(file.data() + 16);
  const std::uint64_t available = file.size() - kModelFileHeaderSize - kModelFileChecksumSize;
  if (payload_length != available)
    throw ModelFileError(source + ": the header announces " + std::to_string(payload_length) +
                         " payload bytes but the file holds " + std::to_string(available) +
                         (payload_length > available ? " (truncated)" : " (trailing bytes)"));
  const std::string_view checked = file.substr(0, file.size() - kModelFileChecksumSize);
  const auto stored = load_little_endian<std::uint64_t>(file.data() + checked.size());
  if (stored != fnv1a64(checked)) throw ModelFileError(source + ": checksum mismatch (the file is corrupted)");
  return {kind, std::string(file.substr(kModelFileHeaderSize, static_cast<std::size_t>(payload_length)))};
}

namespace {

// Appends up to `size` bytes read from `fd` to `out` (fewer at its end), growing `out` by
// at most 1 MiB at a time: a pipe that ends early never costs the length it announced.
void read_up_to(int fd, std::string& out, std::size_t size, const std::string& path) {
  constexpr std::size_t kChunk = std::size_t{1} << 20;
  for (std::size_t left = size; left > 0;) {
    const std::size_t start = out.size(), want = std::min(left, kChunk);
    out.resize(start + want);
    ssize_t n = -1;
    do n = ::read(fd, out.data() + start, want);
    while (n < 0 && errno == EINTR);
    if (n < 0) {
      const std::string why = system_error(path + ": cannot read the model file");
      ::close(fd);
      throw ModelFileError(why);
    }
    out.resize(start + static_cast<std::size_t>(n));
    if (n == 0) break;
    left -= static_cast<std::size_t>(n);
  }
}

}  // namespace

ModelFileContents read_model_file(const std::string& path) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) throw ModelFileError(system_error(path + ": cannot open the model file"));
  struct stat info {};
  if (::fstat(fd, &info) == 0 && S_ISDIR(info.st_mode)) {
    ::close(fd);
    throw ModelFileError(path + ": is a folder, not a model file");
  }
  // The header first: a file that is not a model, or announces more than the limit or
  // than it holds, is refused before its body is read (a 10 GiB file cost 10 GiB).
  std::string file;
  read_up_to(fd, file, kModelFileHeaderSize, path);
  if (file.size() >= sizeof kModelFileMagic && std::memcmp(file.data(), kModelFileMagic, sizeof kModelFileMagic) != 0) {
    ::close(fd);
    throw ModelFileError(path + ": not a decant model file (bad magic)");
  }
  if (file.size() == kModelFileHeaderSize && std::memcmp(file.data(), kModelFileMagic, sizeof kModelFileMagic) == 0) {
    const auto payload_length = load_little_endian<std::uint64_t>(file.data() + 16);
    const bool regular = S_ISREG(info.st_mode);
    const std::uint64_t held = regular && static_cast<std::uint64_t>(info.st_size) >= kModelFileHeaderSize
                                   ? static_cast<std::uint64_t>(info.st_size) - kModelFileHeaderSize
                                   : 0;
    if (payload_length > kModelFileMaxBytes) {
      ::close(fd);
      throw ModelFileError(path + ": the header announces " + std::to_string(payload_length) +
                           " payload bytes, more than the " + std::to_string(kModelFileMaxBytes >> 20) +
                           " MiB limit of a model file (corrupted or forged)");
    }
    // Up to the announced length and one byte more (so trailing bytes are still seen),
    // and never past a regular file's own end.
    const std::uint64_t wanted = payload_length + kModelFileChecksumSize + 1;
    read_up_to(fd, file, static_cast<std::size_t>(regular ? std::min(held, wanted) : wanted), path);
  }
  ::close(fd);
  return parse_model_file(file, path);
}

std::string read_model_file(const std::string& path, ModelFileKind expected) {
  ModelFileContents contents = read_model_file(path);
  if (contents.kind != expected)
    throw ModelFileError(path + ": holds a " + std::string(model_file_kind_name(contents.kind)) + " model, not a " +
                         std::string(model_file_kind_name(expected)));
  return std::move(contents.payload);
}

}  // namespace decant
