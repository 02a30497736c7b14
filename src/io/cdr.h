#pragma once

// OMG CDR (XCDR1), as ROS 2's middlewares serialize messages: a 4-byte encapsulation header
// (00 01 00 00 little-endian, 00 00 00 00 big-endian), then each field aligned to its own size
// (at most 8) counted from the byte after the header; strings and sequences are a uint32 count
// first, strings counting their terminating NUL. Internal to io.

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace vantage::detail {

// Reads one CDR-encoded message field by field. Every count is checked against the bytes left
// before anything is allocated for it.
class CdrReader {
 public:
  // `source` names the message in errors (a bag, topic and time).
  // @throws InputError naming `source`: fewer than 4 bytes, or an encapsulation other than CDR.
  CdrReader(const std::vector<std::uint8_t>& data, std::string source);

  std::uint8_t U8(const char* field);
  bool Bool(const char* field);
  std::uint32_t U32(const char* field);
  std::int32_t I32(const char* field);
  double F64(const char* field);
  std::string String(const char* field);
  std::vector<std::uint8_t> Bytes(const char* field);           // sequence<uint8>
  std::vector<double> Doubles(const char* field);               // sequence<double>
  void Doubles(double* out, std::size_t n, const char* field);  // double[n]

 private:
  void Align(std::size_t n);
  void Need(std::uint64_t n, const char* field) const;
  std::uint64_t Count(std::size_t element_size, const char* field);
  template <typename T>
  T Read(const char* field);

  const std::vector<std::uint8_t>& data_;
  std::string source_;
  std::size_t pos_ = 4;
  bool little_ = true;
};

}  // namespace vantage::detail
