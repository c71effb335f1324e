// The one binary format of checkpoints: a sequence of records, each a type tag, a key and a
// value of checked length, read back in the order written; a section is a record whose value is
// itself such a sequence. A file wraps the records with a header:
//
//   "STRANDCK" | format version (u32) | payload length (u64) | crc32 of the payload (u32) | payload
//
// and a record is: tag (u8) | key length (u8) | key | value length (u64) | value. Numbers are
// the host's (little-endian IEEE doubles and two's-complement integers on every supported
// machine). Every read checks the key, the tag and the length, so a damaged or foreign file is
// an InputError "<file>: corrupt checkpoint: ..." (one line), never a silent misread; no read
// allocates more than the bytes that remain.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <span>
#include <string>
#include <string_view>

#include "strand/api.hpp"

namespace strand {

class STRAND_API CheckpointWriter {
 public:
  void put(std::string_view key, double value);
  void put(std::string_view key, std::int64_t value);
  void put(std::string_view key, std::span<const double> values);
  void put(std::string_view key, const Eigen::ArrayXd& values);
  void put(std::string_view key, const Eigen::ArrayXcd& values);
  void put(std::string_view key, std::string_view text);
  // A section: the records another writer made (its records()).
  void put_section(std::string_view key, std::string_view records);

  const std::string& records() const { return records_; }
  // The records as a whole file: the header, then the records as its payload.
  std::string file() const;

  enum class Tag : std::uint8_t { real = 1, integer, reals, complexes, text, section };

 private:
  void put_record(Tag tag, std::string_view key, const void* value, std::size_t size);
  std::string records_;
};

class STRAND_API CheckpointReader {
 public:
  // Records as CheckpointWriter::records() made them, their framing checked at once (tags,
  // lengths, nested sections); `origin` (the file) starts every error message, which names
  // keys within `section` (a section's name, as "history"). The reader views the bytes, which
  // must outlive it (and every section it hands out).
  CheckpointReader(std::string_view records, std::string origin, std::string_view section = {});
  // A whole file: "<origin>: not a strand checkpoint" unless it starts with the magic, then the
  // format version, the payload length and the checksum are checked.
  static CheckpointReader from_file(std::string_view file, std::string origin);

  // The next record, which must have this key and type.
  double get_real(std::string_view key);
  std::int64_t get_integer(std::string_view key);
  Eigen::ArrayXd get_reals(std::string_view key);
  Eigen::ArrayXcd get_complexes(std::string_view key);
  std::string get_text(std::string_view key);
  CheckpointReader section(std::string_view key);

  // The records not yet read.
  std::string_view records() const { return records_.substr(pos_); }
  bool at_end() const { return pos_ == records_.size(); }
  // Refuses records left over (call after the last read).
  void finish() const;
  // Throws "<origin>: corrupt checkpoint: <what>" (for a value the reader of a section refuses).
  [[noreturn]] void corrupt(std::string_view what) const;

 private:
  struct Record {
    CheckpointWriter::Tag tag;
    std::string_view key, value;
  };
  // The record at pos_ (framing only), or a corrupt() naming what is wrong.
  Record peek(std::size_t& size) const;
  Record next(std::string_view key, CheckpointWriter::Tag tag);
  std::string within() const;  // " in 'history/level'", or nothing at the top
  std::string_view records_;
  std::size_t pos_ = 0;
  std::string origin_, path_;  // path_: the enclosing sections, "history/level/" (in messages)
};

}  // namespace strand
