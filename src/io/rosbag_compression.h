#pragma once

// The compressions of MCAP chunks and the CRC that guards them. Internal to io.

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace vantage::detail {

// Decompresses `size` bytes at `data` compressed with `compression` ("zstd", or "lz4" in LZ4's
// frame format) to exactly `uncompressed_size` bytes (at most kMaxBagChunkBytes, checked by the
// caller), the output growing as the data really decompresses. `where` starts messages.
// @throws InputError naming `where`: an unknown compression, a corrupt stream, or a stream that
// decompresses to more or fewer bytes than `uncompressed_size`.
std::vector<std::uint8_t> Decompress(const std::string& compression, const std::uint8_t* data,
                                     std::size_t size, std::size_t uncompressed_size,
                                     const std::string& where);

// Decompresses one message that rosbag2's MESSAGE compression mode stored as a zstd stream (one
// or more frames, with or without their content size), to at most `max_bytes`.
// @throws InputError naming `where`: not zstd data, a corrupt or truncated stream, or more than
// `max_bytes` bytes.
std::vector<std::uint8_t> DecompressZstdMessage(const std::uint8_t* data, std::size_t size,
                                                std::size_t max_bytes, const std::string& where);

// Decompresses the file at `path` that rosbag2's FILE compression mode wrote (the storage file
// as one zstd stream) to `out_path`, streaming, so neither is held in memory.
// @throws InputError naming `path`: unreadable, not zstd, corrupt or truncated, or `out_path`
// not writable (the disk full among others).
void DecompressZstdFile(const std::string& path, const std::string& out_path);

// The first four bytes of every zstd frame.
constexpr unsigned char kZstdMagic[4] = {0x28, 0xB5, 0x2F, 0xFD};

// The CRC-32 (ISO-HDLC, zlib's crc32) of `size` bytes at `data`, as MCAP stores it.
std::uint32_t Crc32(const std::uint8_t* data, std::size_t size);

}  // namespace vantage::detail
