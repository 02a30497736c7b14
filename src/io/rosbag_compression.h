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

// The CRC-32 (ISO-HDLC, zlib's crc32) of `size` bytes at `data`, as MCAP stores it.
std::uint32_t Crc32(const std::uint8_t* data, std::size_t size);

}  // namespace vantage::detail
