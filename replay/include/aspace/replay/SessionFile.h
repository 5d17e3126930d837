#pragma once
// aspace::replay — recorded sessions: the append-only session file (writer, reader with recovery),
// the recorder that tees the live bus into it, the replayer that publishes it again on the same
// wire contract, and exports (C3D, CSV). May use: stream, acquisition, base, proto.
// SessionFile: reads a session file, whatever state the recorder left it in. A file with a valid
// footer was closed cleanly: its summary and seek index are read from the footer's records and the
// records are checked as they are visited. A file without one (the recorder was killed, the disk
// filled, the power went) is recovered on open: every record is scanned and checked, the summary
// and index are rebuilt, a torn tail is dropped with a warning, and a corrupt record in the middle
// is skipped (the scan resynchronises on the next valid record) and reported.
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "aspace/base/FileMapping.h"
#include "aspace/replay/SessionFormat.h"
#include "aspace/replay/SessionStatistics.h"
#include "aspace/replay/SessionWriter.h"

namespace aspace::replay {

struct RecordView {
  std::uint64_t offset = 0;
  RecordType type = RecordType::Message;
  std::int64_t receive_ns = 0;
  std::string_view body;
};

/// A stretch of the file that is not a valid record.
struct FileIssue {
  std::uint64_t offset = 0;
  std::uint64_t length = 0;
  std::string what;
};

class SessionFile {
 public:
  /// Maps and checks `path`. Throws SessionError naming the file when it cannot be opened, is not a
  /// session file (magic, header CRC) or has an unsupported major version. `name`, when given, is
  /// what path() and messages call the file (an MCAP file converted in memory is named after it).
  explicit SessionFile(const std::string& path, const std::string& name = {});
  ~SessionFile();
  SessionFile(const SessionFile&) = delete;
  SessionFile& operator=(const SessionFile&) = delete;

  bool closedCleanly() const { return clean_; }
  /// Problems found while opening (recovery scan) or by verify().
  const std::vector<FileIssue>& issues() const { return issues_; }
  std::uint64_t tornTailBytes() const { return torn_tail_bytes_; }
  std::uint64_t corruptRecords() const { return corrupt_records_; }
  const SessionStatistics& statistics() const { return statistics_; }
  const std::vector<IndexEntry>& index() const { return index_; }
  const std::string& path() const { return path_; }
  std::uint64_t size() const { return size_; }
  /// End of the data records (before Index/Summary/Footer, or before a torn tail).
  std::uint64_t dataEnd() const { return data_end_; }
  std::int64_t createdUnixNs() const { return created_unix_ns_; }

  /// Visits every valid data record from `from` (a record offset, e.g. from offsetAtOrBefore) in
  /// file order; `visit` returns false to stop. Corrupt stretches are skipped and appended to
  /// `issues` when given.
  void forEach(std::uint64_t from, const std::function<bool(const RecordView&)>& visit,
               std::vector<FileIssue>* issues = nullptr) const;
  void forEach(const std::function<bool(const RecordView&)>& visit) const { forEach(kFirstRecord, visit); }
  /// Offset of an indexed record received at or before receive_ns (the first record if none).
  std::uint64_t offsetAtOrBefore(std::int64_t receive_ns) const;
  /// Scans the whole file checking every record; adds what it finds to issues() and counts it in
  /// corruptRecords(). Returns the count found by this scan. A file closed cleanly is otherwise
  /// checked only as records are visited: readers that must not skip silently verify first.
  std::size_t verify();
  /// Content of an attachment record (the model in use). nullopt when none of that kind.
  std::optional<std::string> attachment(std::uint8_t kind, std::string* name = nullptr) const;

  /// Splits a Message record body. False when it is malformed.
  static bool splitMessage(std::string_view body, std::string_view& topic, std::string_view& payload);

  struct RepairReport {
    std::uint64_t size = 0;             ///< the file's size afterwards
    bool was_clean = false;             ///< footer valid and every record checked out: nothing done
    std::uint64_t torn_tail_bytes = 0;  ///< dropped from the end
    std::vector<FileIssue> corrupt;     ///< corrupt records inside the data (kept, skipped by readers)
  };
  /// Makes a file clean in place. A recovered file: truncates the torn tail (and any partial
  /// index/summary/footer) at dataEnd() and appends Index, Summary and Footer. A file closed
  /// cleanly is verified first: when corrupt records are found inside it the index and summary are
  /// rebuilt from what is readable (the summary counts the corrupt records) and written again.
  /// Nothing before dataEnd() is rewritten. Throws SessionError on I/O failure.
  static RepairReport repair(const std::string& path);

  static constexpr std::uint64_t kFirstRecord = SessionFormat::kHeaderSize;

 private:
  bool readFooter();
  void recover();
  /// Length of the valid record at pos (head + body), 0 when there is none; `why` says why not.
  std::size_t validRecordAt(std::uint64_t pos, std::uint64_t end, std::string* why) const;
  std::uint64_t nextValidRecord(std::uint64_t from, std::uint64_t end) const;

  std::string path_;
  base::FileMapping map_;
  const std::uint8_t* data_ = nullptr;  // map_.data()
  std::uint64_t size_ = 0;
  std::uint64_t data_end_ = 0;
  std::int64_t created_unix_ns_ = 0;
  bool clean_ = false;
  std::uint64_t torn_tail_bytes_ = 0;
  std::uint64_t corrupt_records_ = 0;
  std::vector<FileIssue> issues_;
  std::vector<IndexEntry> index_;
  SessionStatistics statistics_;
};

}  // namespace aspace::replay
