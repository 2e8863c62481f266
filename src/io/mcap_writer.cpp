#include "rendezvous/io/mcap_writer.hpp"

#include <zlib.h>

#include <cerrno>
#include <cstring>

#include "rendezvous/io/run_output.hpp"

namespace rendezvous {
namespace {

// Opcodes of the records written (MCAP spec, "Records").
constexpr std::uint8_t kHeader = 0x01, kFooter = 0x02, kSchema = 0x03, kChannel = 0x04, kMessage = 0x05,
                       kChunk = 0x06, kMessageIndex = 0x07, kChunkIndex = 0x08, kStatistics = 0x0B,
                       kSummaryOffset = 0x0E, kDataEnd = 0x0F;
constexpr std::uint8_t kMagic[8] = {0x89, 'M', 'C', 'A', 'P', 0x30, '\r', '\n'};
// A chunk is closed once its records reach this size (ros2 bag's default is 768 KiB).
constexpr std::size_t kChunkSize = 768 * 1024;

/// Little-endian field encoding of MCAP records.
class Bytes {
 public:
  Bytes& u8(std::uint8_t v) { return raw(&v, 1); }
  Bytes& u16(std::uint16_t v) { return le(v, 2); }
  Bytes& u32(std::uint32_t v) { return le(v, 4); }
  Bytes& u64(std::uint64_t v) { return le(v, 8); }
  Bytes& str(const std::string& s) {
    u32(static_cast<std::uint32_t>(s.size()));
    return raw(s.data(), s.size());
  }
  Bytes& raw(const void* p, std::size_t n) {
    const auto* b = static_cast<const std::uint8_t*>(p);
    v_.insert(v_.end(), b, b + n);
    return *this;
  }
  Bytes& raw(const std::vector<std::uint8_t>& b) { return raw(b.data(), b.size()); }
  const std::vector<std::uint8_t>& data() const { return v_; }
  std::size_t size() const { return v_.size(); }

 private:
  Bytes& le(std::uint64_t v, int n) {
    for (int k = 0; k < n; ++k) v_.push_back(static_cast<std::uint8_t>(v >> (8 * k)));
    return *this;
  }
  std::vector<std::uint8_t> v_;
};

/// <opcode><u64 length><body>
std::vector<std::uint8_t> record(std::uint8_t opcode, const Bytes& body) {
  Bytes r;
  r.u8(opcode).u64(body.size()).raw(body.data());
  return r.data();
}

std::uint32_t crc32_of(std::uint32_t crc, const std::uint8_t* p, std::size_t n) {
  while (n > 0) {  // zlib's length is a uInt
    const auto k = static_cast<uInt>(std::min<std::size_t>(n, 1u << 30));
    crc = static_cast<std::uint32_t>(::crc32(crc, p, k));
    p += k;
    n -= k;
  }
  return crc;
}

}  // namespace

McapWriter::McapWriter(std::string path, std::string profile, std::string library)
    : path_(std::move(path)) {
  file_ = std::fopen(partial_path().c_str(), "wb");
  if (!file_) throw OutputError(partial_path() + ": cannot create: " + std::strerror(errno));
  put(std::vector<std::uint8_t>(std::begin(kMagic), std::end(kMagic)));
  Bytes h;
  h.str(profile).str(library);
  put(record(kHeader, h));
}

McapWriter::~McapWriter() {
  if (closed_ || !file_) return;
  try {
    close();
  } catch (...) {
    if (file_) std::fclose(file_);
    file_ = nullptr;
  }
}

std::string McapWriter::partial_path() const { return path_ + ".partial"; }

void McapWriter::put(const std::vector<std::uint8_t>& bytes) {
  if (std::fwrite(bytes.data(), 1, bytes.size(), file_) != bytes.size())
    throw OutputError(path_ + ": write failed: " + std::strerror(errno));
  data_crc_ = crc32_of(data_crc_, bytes.data(), bytes.size());
  offset_ += bytes.size();
}

std::uint16_t McapWriter::add_schema(const std::string& name, const std::string& encoding,
                                     const std::string& data) {
  const auto id = static_cast<std::uint16_t>(schema_records_.size() + 1);
  Bytes b;
  b.u16(id).str(name).str(encoding).str(data);  // data: uint32 length-prefixed bytes
  schema_records_.push_back(record(kSchema, b));
  const auto& r = schema_records_.back();
  chunk_.insert(chunk_.end(), r.begin(), r.end());
  return id;
}

std::uint16_t McapWriter::add_channel(std::uint16_t schema_id, const std::string& topic,
                                      const std::string& message_encoding,
                                      const std::map<std::string, std::string>& metadata) {
  const auto id = static_cast<std::uint16_t>(channel_records_.size() + 1);
  Bytes meta;
  for (const auto& [k, v] : metadata) meta.str(k).str(v);
  Bytes b;
  b.u16(id).u16(schema_id).str(topic).str(message_encoding);
  b.u32(static_cast<std::uint32_t>(meta.size())).raw(meta.data());
  channel_records_.push_back(record(kChannel, b));
  const auto& r = channel_records_.back();
  chunk_.insert(chunk_.end(), r.begin(), r.end());
  channel_counts_[id];  // listed in Statistics even when it gets no message
  return id;
}

void McapWriter::write(std::uint16_t channel_id, std::uint32_t sequence, std::uint64_t log_time_ns,
                       std::uint64_t publish_time_ns, std::span<const std::uint8_t> data) {
  if (channel_id == 0 || channel_id > channel_records_.size())
    throw OutputError(path_ + ": message on unknown channel " + std::to_string(channel_id));
  Bytes b;
  b.u16(channel_id).u32(sequence).u64(log_time_ns).u64(publish_time_ns).raw(data.data(), data.size());
  const bool first_in_chunk = chunk_index_.empty();
  chunk_index_[channel_id].emplace_back(log_time_ns, chunk_.size());
  const auto r = record(kMessage, b);
  chunk_.insert(chunk_.end(), r.begin(), r.end());
  if (first_in_chunk) {
    chunk_start_ = chunk_end_ = log_time_ns;
  } else {
    chunk_start_ = std::min(chunk_start_, log_time_ns);
    chunk_end_ = std::max(chunk_end_, log_time_ns);
  }
  start_time_ = message_count_ == 0 ? log_time_ns : std::min(start_time_, log_time_ns);
  end_time_ = message_count_ == 0 ? log_time_ns : std::max(end_time_, log_time_ns);
  ++message_count_;
  ++channel_counts_[channel_id];
  if (chunk_.size() >= kChunkSize) flush_chunk();
}

void McapWriter::flush_chunk() {
  if (chunk_.empty()) return;
  ChunkIndexEntry e{};
  e.start_time = chunk_start_;
  e.end_time = chunk_end_;
  e.offset = offset_;
  e.uncompressed_size = chunk_.size();
  Bytes c;
  c.u64(chunk_start_).u64(chunk_end_).u64(chunk_.size());
  c.u32(crc32_of(0, chunk_.data(), chunk_.size())).str("");  // uncompressed
  c.u64(chunk_.size()).raw(chunk_);
  const auto chunk_record = record(kChunk, c);
  put(chunk_record);
  e.length = chunk_record.size();
  e.index_offset_start = offset_;
  for (const auto& [channel, entries] : chunk_index_) {
    Bytes m;
    m.u16(channel).u32(static_cast<std::uint32_t>(entries.size() * 16));
    for (const auto& [t, off] : entries) m.u64(t).u64(off);
    e.index_offsets[channel] = offset_;
    put(record(kMessageIndex, m));
  }
  e.index_length = offset_ - e.index_offset_start;
  chunk_indexes_.push_back(std::move(e));
  chunk_.clear();
  chunk_index_.clear();
}

void McapWriter::close() {
  if (closed_) return;
  flush_chunk();
  Bytes de;
  de.u32(data_crc_);  // CRC-32 of every byte before the DataEnd record
  put(record(kDataEnd, de));

  // Summary section: one group per record kind, each located by a Summary Offset.
  const std::uint64_t summary_start = offset_;
  std::uint32_t crc = 0;
  auto put_summary = [&](const std::vector<std::uint8_t>& r) {
    put(r);
    crc = crc32_of(crc, r.data(), r.size());
  };
  struct Group {
    std::uint8_t opcode;
    std::uint64_t start, length;
  };
  std::vector<Group> groups;
  auto group = [&](std::uint8_t opcode, const std::vector<std::vector<std::uint8_t>>& records) {
    if (records.empty()) return;
    const std::uint64_t start = offset_;
    for (const auto& r : records) put_summary(r);
    groups.push_back({opcode, start, offset_ - start});
  };
  group(kSchema, schema_records_);
  group(kChannel, channel_records_);
  {
    Bytes s;
    s.u64(message_count_).u16(static_cast<std::uint16_t>(schema_records_.size()));
    s.u32(static_cast<std::uint32_t>(channel_records_.size())).u32(0).u32(0);  // attachments, metadata
    s.u32(static_cast<std::uint32_t>(chunk_indexes_.size())).u64(start_time_).u64(end_time_);
    Bytes counts;
    for (const auto& [ch, n] : channel_counts_) counts.u16(ch).u64(n);
    s.u32(static_cast<std::uint32_t>(counts.size())).raw(counts.data());
    group(kStatistics, {record(kStatistics, s)});
  }
  {
    std::vector<std::vector<std::uint8_t>> indexes;
    for (const auto& e : chunk_indexes_) {
      Bytes b;
      b.u64(e.start_time).u64(e.end_time).u64(e.offset).u64(e.length);
      Bytes offs;
      for (const auto& [ch, off] : e.index_offsets) offs.u16(ch).u64(off);
      b.u32(static_cast<std::uint32_t>(offs.size())).raw(offs.data());
      b.u64(e.index_length).str("").u64(e.uncompressed_size).u64(e.uncompressed_size);
      indexes.push_back(record(kChunkIndex, b));
    }
    group(kChunkIndex, indexes);
  }
  const std::uint64_t summary_offset_start = offset_;
  for (const auto& g : groups) {
    Bytes so;
    so.u8(g.opcode).u64(g.start).u64(g.length);
    put_summary(record(kSummaryOffset, so));
  }
  // Footer: its CRC covers the summary, the summary offsets and the footer up to the CRC.
  Bytes f;
  f.u8(kFooter).u64(8 + 8 + 4).u64(summary_start).u64(summary_offset_start);
  crc = crc32_of(crc, f.data().data(), f.size());
  f.u32(crc);
  put(f.data());
  put(std::vector<std::uint8_t>(std::begin(kMagic), std::end(kMagic)));
  closed_ = true;
  const int rc = std::fclose(file_);
  file_ = nullptr;
  if (rc != 0) throw OutputError(partial_path() + ": close failed: " + std::strerror(errno));
  if (std::rename(partial_path().c_str(), path_.c_str()) != 0)
    throw OutputError(path_ +
                      ": cannot rename the finished recording into place: " + std::strerror(errno));
}

}  // namespace rendezvous
