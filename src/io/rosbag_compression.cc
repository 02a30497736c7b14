// zstd and LZ4 frames through Debian's libzstd and liblz4, CRC-32 through zlib.

#include "rosbag_compression.h"

#include <lz4frame.h>
#include <zlib.h>
#include <zstd.h>

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <memory>

#include "vantage/core/error.h"

namespace vantage::detail {
namespace {

// A decoder's output, grown as it fills up to one byte more than its limit (that byte tells a
// stream that holds more): the chunk's uncompressed_size, exactly, or for a message at most
// `max_bytes`. Memory follows what the data really decompresses to, not what a header claims:
// a few kB cannot make the reader allocate 512 MiB.
class Output {
 public:
  // Exactly `expected` bytes, from `compressed` bytes.
  Output(std::size_t expected, std::size_t compressed)
      : Output(expected, compressed * 8 + 4096, true) {}
  // At most `max_bytes` bytes, `first` of them allocated at once.
  static Output AtMost(std::size_t max_bytes, std::size_t first) {
    return Output(max_bytes, first, false);
  }
  // Makes room for the decoder; false when the output is full at its cap.
  bool MakeRoom() {
    if (written_ < bytes_.size()) return true;
    if (bytes_.size() == cap_) return false;
    bytes_.resize(std::min(cap_, 2 * bytes_.size()));
    return true;
  }
  std::uint8_t* Here() { return bytes_.data() + written_; }
  std::size_t Room() const { return bytes_.size() - written_; }
  void Advance(std::size_t n) { written_ += n; }
  std::size_t written() const { return written_; }

  // The output, checked against the limit (and to be exactly it for a chunk).
  std::vector<std::uint8_t> Take(const char* codec, const std::string& where) {
    if (!exact_) {
      VANTAGE_THROW_UNLESS(written_ <= limit_, where << ": " << codec << " message decompresses to "
                                                     << "more than " << limit_ << " bytes");
    } else {
      VANTAGE_THROW_UNLESS(written_ <= limit_, where << ": " << codec
                                                     << " data decompresses to more than "
                                                     << "uncompressed_size " << limit_ << " bytes");
      VANTAGE_THROW_UNLESS(written_ == limit_, where << ": " << codec << " data decompresses to "
                                                     << written_ << " bytes, uncompressed_size "
                                                     << "is " << limit_);
    }
    bytes_.resize(written_);
    return std::move(bytes_);
  }

 private:
  Output(std::size_t limit, std::size_t first, bool exact)
      : limit_(limit), cap_(limit + 1), exact_(exact) {
    bytes_.resize(std::min(cap_, std::max<std::size_t>(first, 1)));
  }
  std::size_t limit_, cap_;
  bool exact_;
  std::vector<std::uint8_t> bytes_;
  std::size_t written_ = 0;
};

struct FreeZstd {
  void operator()(ZSTD_DCtx* context) const { ZSTD_freeDCtx(context); }
};

// Decodes a zstd stream (frames one after the other) into `out`.
std::vector<std::uint8_t> DecompressZstdInto(Output out, const std::uint8_t* data, std::size_t size,
                                             const std::string& where) {
  std::unique_ptr<ZSTD_DCtx, FreeZstd> context(ZSTD_createDCtx());
  VANTAGE_DEMAND(context != nullptr);
  ZSTD_inBuffer in{data, size, 0};
  std::size_t hint = 1;  // 0 exactly when a frame has ended and been flushed whole
  while (in.pos < in.size || hint != 0) {
    if (!out.MakeRoom()) break;  // Take() reports the excess
    ZSTD_outBuffer o{out.Here(), out.Room(), 0};
    const std::size_t consumed = in.pos;
    hint = ZSTD_decompressStream(context.get(), &o, &in);
    VANTAGE_THROW_UNLESS(!ZSTD_isError(hint), where << ": zstd: " << ZSTD_getErrorName(hint));
    out.Advance(o.pos);
    // No progress with room to write and nothing left to read: the frame is cut off.
    VANTAGE_THROW_UNLESS(hint == 0 || o.pos > 0 || in.pos > consumed,
                         where << ": zstd data ends inside a frame (truncated)");
  }
  return out.Take("zstd", where);
}

std::vector<std::uint8_t> DecompressZstd(const std::uint8_t* data, std::size_t size,
                                         std::size_t uncompressed_size, const std::string& where) {
  return DecompressZstdInto(Output(uncompressed_size, size), data, size, where);
}

struct FreeLz4 {
  void operator()(LZ4F_dctx* context) const { LZ4F_freeDecompressionContext(context); }
};

std::vector<std::uint8_t> DecompressLz4(const std::uint8_t* data, std::size_t size,
                                        std::size_t uncompressed_size, const std::string& where) {
  LZ4F_dctx* raw = nullptr;
  const std::size_t created = LZ4F_createDecompressionContext(&raw, LZ4F_VERSION);
  std::unique_ptr<LZ4F_dctx, FreeLz4> context(raw);
  VANTAGE_THROW_UNLESS(!LZ4F_isError(created), where << ": lz4: " << LZ4F_getErrorName(created));
  Output out(uncompressed_size, size);
  std::size_t in = 0;
  std::size_t hint = 1;  // 0 exactly at a frame's end
  // One frame after another until the input ends.
  while (in < size) {
    if (!out.MakeRoom()) break;  // Take() reports the excess
    std::size_t out_size = out.Room();
    std::size_t in_size = size - in;
    hint = LZ4F_decompress(context.get(), out.Here(), &out_size, data + in, &in_size, nullptr);
    VANTAGE_THROW_UNLESS(!LZ4F_isError(hint), where << ": lz4: " << LZ4F_getErrorName(hint));
    in += in_size;
    out.Advance(out_size);
    VANTAGE_THROW_UNLESS(in_size > 0 || out_size > 0, where << ": lz4 data makes no progress");
  }
  VANTAGE_THROW_UNLESS(hint == 0 || out.written() > uncompressed_size,
                       where << ": lz4 data ends inside a frame (truncated)");
  return out.Take("lz4", where);
}

}  // namespace

std::vector<std::uint8_t> Decompress(const std::string& compression, const std::uint8_t* data,
                                     std::size_t size, std::size_t uncompressed_size,
                                     const std::string& where) {
  if (compression == "zstd") return DecompressZstd(data, size, uncompressed_size, where);
  if (compression == "lz4") return DecompressLz4(data, size, uncompressed_size, where);
  VANTAGE_THROW(where << ": compression '" << compression
                      << "' is not supported (\"\" for none, zstd or lz4)");
}

std::vector<std::uint8_t> DecompressZstdMessage(const std::uint8_t* data, std::size_t size,
                                                std::size_t max_bytes, const std::string& where) {
  VANTAGE_THROW_UNLESS(size >= 4 && std::memcmp(data, kZstdMagic, 4) == 0,
                       where << ": not zstd data (the bag's compression_mode is MESSAGE)");
  // The frame's content size, when the writer stored it (rosbag2's ZSTD_compress does), sizes
  // the output once; it is a claim, so the output still grows only as the data decompresses.
  const unsigned long long claimed = ZSTD_getFrameContentSize(data, size);
  const bool known = claimed != ZSTD_CONTENTSIZE_UNKNOWN && claimed != ZSTD_CONTENTSIZE_ERROR;
  const std::size_t first =
      known ? static_cast<std::size_t>(std::min<unsigned long long>(claimed + 1, size * 256ULL))
            : size * 8 + 4096;
  return DecompressZstdInto(Output::AtMost(max_bytes, first), data, size, where);
}

namespace {

struct CloseFile {
  void operator()(std::FILE* f) const { std::fclose(f); }
};

}  // namespace

void DecompressZstdFile(const std::string& path, const std::string& out_path) {
  std::unique_ptr<std::FILE, CloseFile> source(std::fopen(path.c_str(), "rb"));
  VANTAGE_THROW_UNLESS(source != nullptr, path << ": cannot be read");
  std::unique_ptr<std::FILE, CloseFile> sink(std::fopen(out_path.c_str(), "wb"));
  VANTAGE_THROW_UNLESS(sink != nullptr,
                       path << ": cannot write its decompressed copy '" << out_path << "'");
  std::unique_ptr<ZSTD_DCtx, FreeZstd> context(ZSTD_createDCtx());
  VANTAGE_DEMAND(context != nullptr);
  std::vector<std::uint8_t> in_bytes(ZSTD_DStreamInSize()), out_bytes(ZSTD_DStreamOutSize());
  std::size_t hint = 1;  // 0 exactly when a frame has ended and been flushed whole
  bool first = true;
  long long offset = 0;
  for (;;) {
    const std::size_t n = std::fread(in_bytes.data(), 1, in_bytes.size(), source.get());
    VANTAGE_THROW_UNLESS(!std::ferror(source.get()), path << ": read error at byte " << offset);
    if (first) {
      VANTAGE_THROW_UNLESS(n >= 4 && std::memcmp(in_bytes.data(), kZstdMagic, 4) == 0,
                           path << ": not zstd data (the bag's compression_mode is FILE)");
      first = false;
    }
    if (n == 0) break;
    ZSTD_inBuffer in{in_bytes.data(), n, 0};
    while (in.pos < in.size) {
      ZSTD_outBuffer o{out_bytes.data(), out_bytes.size(), 0};
      hint = ZSTD_decompressStream(context.get(), &o, &in);
      VANTAGE_THROW_UNLESS(!ZSTD_isError(hint), path << ": zstd: " << ZSTD_getErrorName(hint)
                                                     << " (in the bytes from " << offset << ")");
      VANTAGE_THROW_UNLESS(
          std::fwrite(out_bytes.data(), 1, o.pos, sink.get()) == o.pos,
          path << ": cannot write its decompressed copy '" << out_path << "' (disk full?)");
    }
    offset += static_cast<long long>(n);
  }
  // Flush what the last frame still holds.
  while (hint != 0) {
    ZSTD_inBuffer in{in_bytes.data(), 0, 0};
    ZSTD_outBuffer o{out_bytes.data(), out_bytes.size(), 0};
    hint = ZSTD_decompressStream(context.get(), &o, &in);
    VANTAGE_THROW_UNLESS(!ZSTD_isError(hint), path << ": zstd: " << ZSTD_getErrorName(hint));
    if (o.pos == 0) break;
    VANTAGE_THROW_UNLESS(
        std::fwrite(out_bytes.data(), 1, o.pos, sink.get()) == o.pos,
        path << ": cannot write its decompressed copy '" << out_path << "' (disk full?)");
  }
  VANTAGE_THROW_UNLESS(
      hint == 0, path << ": zstd data ends inside a frame (truncated, " << offset << " bytes)");
  VANTAGE_THROW_UNLESS(
      std::fclose(sink.release()) == 0,
      path << ": cannot write its decompressed copy '" << out_path << "' (disk full?)");
}

std::uint32_t Crc32(const std::uint8_t* data, std::size_t size) {
  uLong crc = crc32(0L, Z_NULL, 0);
  // zlib takes uInt lengths: feed it in pieces below 4 GiB.
  while (size > 0) {
    const std::size_t piece = std::min<std::size_t>(size, 1u << 30);
    crc = crc32(crc, data, static_cast<uInt>(piece));
    data += piece;
    size -= piece;
  }
  return static_cast<std::uint32_t>(crc);
}

}  // namespace vantage::detail
