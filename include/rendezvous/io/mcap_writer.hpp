#pragma once

#include <cstdint>
#include <cstdio>
#include <map>
#include <span>
#include <string>
#include <vector>

namespace rendezvous {

/// Writes an MCAP file (https://mcap.dev/spec, major version 0), the container
/// ROS 2 bags use by default: magic, Header, a data section of uncompressed
/// Chunks each followed by its Message Index records, DataEnd, a Summary
/// (Schemas, Channels, Statistics, Chunk Indexes), Summary Offsets, Footer, magic.
/// Every CRC the format defines is written (zlib's CRC-32). docs/file-formats.md,
/// "MCAP", says which schemas and topics the project records.
///
/// Schemas and Channels are written into the chunk that is open when they are
/// added, before any message on them, so a streaming reader meets them first;
/// the Summary repeats them for indexed readers. The file is written as
/// `<path>.partial` and renamed to `path` by close(), so a file under `path` is
/// always complete; one cut short by a crash keeps the `.partial` name and has no
/// Footer, which MCAP readers report.
/// Every I/O failure is an OutputError naming the path.
class McapWriter {
 public:
  /// Creates (truncates) `<path>.partial` and writes the magic and the Header record.
  /// `profile` is the MCAP profile ("ros2" for ROS 2 CDR messages).
  McapWriter(std::string path, std::string profile, std::string library);
  McapWriter(const McapWriter&) = delete;
  McapWriter& operator=(const McapWriter&) = delete;
  /// Closes the file if close() was not called (best effort, no exception).
  ~McapWriter();

  /// A schema: its `name` (e.g. "geometry_msgs/msg/PoseStamped"), `encoding`
  /// ("ros2msg") and `data` (the definition text). Returns its id (1, 2, ...).
  std::uint16_t add_schema(const std::string& name, const std::string& encoding,
                           const std::string& data);
  /// A channel on `topic` with messages encoded as `message_encoding` ("cdr").
  std::uint16_t add_channel(std::uint16_t schema_id, const std::string& topic,
                            const std::string& message_encoding,
                            const std::map<std::string, std::string>& metadata = {});
  /// One message; times in nanoseconds since the epoch. `data` is the encoded
  /// message (for "cdr": with its 4-byte encapsulation header, as ROS 2 stores it).
  void write(std::uint16_t channel_id, std::uint32_t sequence, std::uint64_t log_time_ns,
             std::uint64_t publish_time_ns, std::span<const std::uint8_t> data);
  /// Flushes the open chunk, writes DataEnd, the Summary and the Footer, closes,
  /// and renames the file to path().
  void close();

  std::uint64_t message_count() const { return message_count_; }
  const std::string& path() const { return path_; }

 private:
  struct ChunkIndexEntry {
    std::uint64_t start_time, end_time, offset, length, index_offset_start, index_length,
        uncompressed_size;
    std::map<std::uint16_t, std::uint64_t> index_offsets;
  };
  void flush_chunk();
  std::string partial_path() const;
  void put(const std::vector<std::uint8_t>& bytes);

  std::string path_;
  std::FILE* file_ = nullptr;
  std::uint64_t offset_ = 0;    // bytes written so far
  std::uint32_t data_crc_ = 0;  // CRC-32 of everything before DataEnd
  // Records of the summary, in the order they are written there.
  std::vector<std::vector<std::uint8_t>> schema_records_, channel_records_;
  // The open chunk: its records, and per channel (log_time, offset in the records).
  std::vector<std::uint8_t> chunk_;
  std::map<std::uint16_t, std::vector<std::pair<std::uint64_t, std::uint64_t>>> chunk_index_;
  std::uint64_t chunk_start_ = 0, chunk_end_ = 0;
  std::vector<ChunkIndexEntry> chunk_indexes_;
  std::map<std::uint16_t, std::uint64_t> channel_counts_;
  std::uint64_t message_count_ = 0, start_time_ = 0, end_time_ = 0;
  bool closed_ = false;
};

}  // namespace rendezvous
