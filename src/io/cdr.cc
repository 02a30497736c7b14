#include "cdr.h"

#include <cstring>
#include <utility>

#include "vantage/core/error.h"

namespace vantage::detail {
namespace {

constexpr std::size_t kHeaderBytes = 4;

bool HostIsLittleEndian() {
  const std::uint16_t one = 1;
  std::uint8_t first = 0;
  std::memcpy(&first, &one, 1);
  return first == 1;
}

}  // namespace

CdrReader::CdrReader(const std::vector<std::uint8_t>& data, std::string source)
    : data_(data), source_(std::move(source)) {
  VANTAGE_THROW_UNLESS(data_.size() >= kHeaderBytes,
                       source_ << ": CDR message of " << data_.size()
                               << " bytes, shorter than its 4-byte encapsulation header");
  // The representation identifier: 0x0000 CDR_BE, 0x0001 CDR_LE; options (bytes 2, 3) unused.
  VANTAGE_THROW_UNLESS(data_[0] == 0 && (data_[1] == 0 || data_[1] == 1),
                       source_ << ": CDR encapsulation " << int{data_[0]} << " " << int{data_[1]}
                               << " is not CDR_LE (0 1) or CDR_BE (0 0)");
  little_ = data_[1] == 1;
}

void CdrReader::Align(std::size_t n) {
  const std::size_t offset = pos_ - kHeaderBytes;
  pos_ += (n - offset % n) % n;
}

void CdrReader::Need(std::uint64_t n, const char* field) const {
  const std::uint64_t left = pos_ <= data_.size() ? data_.size() - pos_ : 0;
  VANTAGE_THROW_UNLESS(n <= left, source_ << ": CDR message of " << data_.size()
                                          << " bytes ends inside " << field << " (" << n
                                          << " bytes needed at offset " << pos_ << ", " << left
                                          << " left)");
}

template <typename T>
T CdrReader::Read(const char* field) {
  Align(sizeof(T));
  Need(sizeof(T), field);
  unsigned char bytes[sizeof(T)];
  std::memcpy(bytes, data_.data() + pos_, sizeof(T));
  if (little_ != HostIsLittleEndian()) {
    for (std::size_t i = 0; i < sizeof(T) / 2; ++i) std::swap(bytes[i], bytes[sizeof(T) - 1 - i]);
  }
  pos_ += sizeof(T);
  T value;
  std::memcpy(&value, bytes, sizeof(T));
  return value;
}

std::uint8_t CdrReader::U8(const char* field) { return Read<std::uint8_t>(field); }
bool CdrReader::Bool(const char* field) { return Read<std::uint8_t>(field) != 0; }
std::uint32_t CdrReader::U32(const char* field) { return Read<std::uint32_t>(field); }
std::int32_t CdrReader::I32(const char* field) { return Read<std::int32_t>(field); }
double CdrReader::F64(const char* field) { return Read<double>(field); }

// A sequence's count, checked against the bytes left (after the elements' alignment).
std::uint64_t CdrReader::Count(std::size_t element_size, const char* field) {
  const std::uint32_t count = U32(field);
  const std::size_t at = pos_;
  Align(element_size);
  const std::uint64_t left = pos_ <= data_.size() ? data_.size() - pos_ : 0;
  VANTAGE_THROW_UNLESS(count <= left / element_size,
                       source_ << ": CDR message of " << data_.size() << " bytes: " << field
                               << " declares " << count << " elements of " << element_size
                               << " bytes at offset " << at << ", only " << left << " bytes left");
  return count;
}

std::string CdrReader::String(const char* field) {
  const std::uint64_t length = Count(1, field);
  std::string s(reinterpret_cast<const char*>(data_.data() + pos_), length);
  pos_ += length;
  // The count includes the terminating NUL; some writers send 0 for an empty string.
  if (!s.empty() && s.back() == '\0') s.pop_back();
  return s;
}

std::vector<std::uint8_t> CdrReader::Bytes(const char* field) {
  const std::uint64_t count = Count(1, field);
  std::vector<std::uint8_t> bytes(data_.begin() + static_cast<std::ptrdiff_t>(pos_),
                                  data_.begin() + static_cast<std::ptrdiff_t>(pos_ + count));
  pos_ += count;
  return bytes;
}

std::vector<double> CdrReader::Doubles(const char* field) {
  const std::uint64_t count = Count(sizeof(double), field);
  std::vector<double> values(count);
  for (double& v : values) v = F64(field);
  return values;
}

void CdrReader::Doubles(double* out, std::size_t n, const char* field) {
  for (std::size_t i = 0; i < n; ++i) out[i] = F64(field);
}

}  // namespace vantage::detail
