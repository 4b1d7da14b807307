#include "engine/strategy/strategy.h"

#include <unistd.h>

#include <charconv>
#include <cmath>
#include <cstring>
#include <filesystem>

#include "engine/core/atomic_file.h"
#include "engine/core/error.h"
#include "engine/core/limits.h"

namespace pushbench {

namespace {
constexpr const char* kMagic = "# pushbench strategy v1";
constexpr const char* kHeader = "px,py,rx,ry,sx,sy,dtheta,source";
// Bounds on the metadata lines (a collected strategy writes about 20, each under 200 bytes), so
// that an upload of `# k=v` lines cannot grow a map of millions of entries.
constexpr size_t kMaxMetadataLines = 256;
constexpr size_t kMaxMetadataLineBytes = 4096;
constexpr int kNumbers = 7;

std::string fmt(double v) {
  char buf[32];
  auto r = std::to_chars(buf, buf + sizeof buf, v);  // shortest form that reads back exactly
  return std::string(buf, r.ptr);
}

std::string header_text(const std::map<std::string, std::string>& meta) {
  std::string out = std::string(kMagic) + "\n";
  for (const auto& [k, v] : meta) out += "# " + k + "=" + v + "\n";
  return out + kHeader + "\n";
}

[[noreturn]] void fail(const std::string& path, size_t line, size_t col, const std::string& why) {
  throw InputError(path + ":" + std::to_string(line) + ":" + std::to_string(col) + ": " + why);
}

}  // namespace

std::string format_sample(const PushSample& s) {
  return fmt(s.p.x) + "," + fmt(s.p.y) + "," + fmt(s.r.x) + "," + fmt(s.r.y) + "," + fmt(s.s.x) +
         "," + fmt(s.s.y) + "," + fmt(s.dtheta) + "," +
         (s.source == SampleSource::kInitial ? "initial" : "supplemental");
}

std::string format_strategy(const PushStrategy& st) {
  std::string out = header_text(st.meta);
  for (const auto& s : st.samples) out += format_sample(s) + "\n";
  return out;
}

PushStrategy load_strategy(const std::string& path, std::string* warning) {
  // Only regular files of a sane size: a directory is no strategy, and /dev/zero never ends.
  std::error_code ec;
  const auto st = std::filesystem::status(path, ec);
  if (!ec && std::filesystem::is_directory(st))
    throw InputError(path + ": is a directory, not a strategy file");
  if (!ec && std::filesystem::exists(st) && !std::filesystem::is_regular_file(st))
    throw InputError(path + ": not a regular file (a strategy is a CSV file)");
  constexpr uintmax_t kMaxBytes = uintmax_t{1} << 30;  // 1 GiB: some 10 million samples
  if (!ec && std::filesystem::is_regular_file(st) &&
      std::filesystem::file_size(path, ec) > kMaxBytes)
    throw InputError(path + ": larger than 1 GiB, not a strategy this program reads");
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (!f) throw InputError(path + ": cannot open strategy: " + std::strerror(errno));
  std::string text;
  char buf[1 << 16];
  for (size_t n; (n = std::fread(buf, 1, sizeof buf, f)) > 0;) text.append(buf, n);
  std::fclose(f);
  return parse_strategy(text, path, warning);
}

namespace {

/// One sample row: seven numbers and a source word; throws InputError naming line and column.
PushSample parse_row(const std::string& line, const std::string& path, size_t line_no) {
  PushSample s;
  double v[kNumbers];
  size_t start = 0;
  for (int c = 0; c <= kNumbers; ++c) {
    const size_t comma = line.find(',', start);
    const bool last = c == kNumbers;
    if (!last && comma == std::string::npos)
      fail(path, line_no, line.size() + 1, "missing column " + std::to_string(c + 2) + " of 8");
    const std::string cell = line.substr(start, last ? std::string::npos : comma - start);
    if (last) {
      if (cell == "initial")
        s.source = SampleSource::kInitial;
      else if (cell == "supplemental")
        s.source = SampleSource::kSupplemental;
      else if (cell.find(',') != std::string::npos)
        fail(path, line_no, start + cell.find(',') + 1, "too many columns (expected 8)");
      else
        fail(path, line_no, start + 1,
             "source must be 'initial' or 'supplemental', got '" + cell + "'");
      break;
    }
    const char* b = cell.data();
    const char* e = cell.data() + cell.size();
    auto r = std::from_chars(b, e, v[c]);
    if (cell.empty() || r.ec != std::errc() || r.ptr != e)
      fail(path, line_no, start + 1,
           "column " + std::to_string(c + 1) + " is not a number: '" + cell + "'");
    if (!std::isfinite(v[c]))
      fail(path, line_no, start + 1, "column " + std::to_string(c + 1) + " is not finite");
    start = comma + 1;
  }
  s.p = {v[0], v[1]};
  s.r = {v[2], v[3]};
  s.s = {v[4], v[5]};
  s.dtheta = v[6];
  // A row no push on a table could have made would send the robot kilometres away.
  const char* what[] = {"stance (px, py)", "robot motion (rx, ry)", "object motion (sx, sy)"};
  const Vec2 vecs[] = {s.p, s.r, s.s};
  for (int k = 0; k < 3; ++k)
    if (norm(vecs[k]) > kMaxTableDiagonal)
      fail(path, line_no, 1,
           std::string(what[k]) + " is " + std::to_string(norm(vecs[k])) +
               " m long; no push on a table of at most 10 m a side makes more than " +
               std::to_string(kMaxTableDiagonal) + " m");
  if (std::abs(s.dtheta) > kPi + 1e-9)
    fail(path, line_no, 1,
         "dtheta is " + std::to_string(s.dtheta) + " rad; a rotation is recorded within [-pi, pi]");
  return s;
}

/// The first line: the magic of this version.
void check_magic(const std::string& line, const std::string& path, size_t line_no) {
  if (line.rfind("# pushbench strategy v", 0) == 0 && line != kMagic)
    fail(path, line_no, 1,
         "unsupported strategy version '" + line.substr(2) + "' (this build reads v1)");
  if (line != kMagic)
    fail(path, line_no, 1,
         "not a pushbench strategy (first line must be '" + std::string(kMagic) + "')");
}

}  // namespace

PushStrategy parse_strategy(const std::string& text, const std::string& path,
                            std::string* warning) {
  PushStrategy st;
  size_t line_no = 0, pos = 0;
  bool seen_magic = false, seen_header = false;
  while (pos < text.size()) {
    const size_t nl = text.find('\n', pos);
    const bool complete = nl != std::string::npos;
    std::string line = text.substr(pos, complete ? nl - pos : std::string::npos);
    pos = complete ? nl + 1 : text.size();
    ++line_no;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (!seen_magic) {
      check_magic(line, path, line_no);
      seen_magic = true;
      continue;
    }
    if (!seen_header) {
      if (line.rfind("#", 0) == 0) {
        if (line.size() > kMaxMetadataLineBytes)
          fail(path, line_no, 1,
               "metadata line of " + std::to_string(line.size()) + " bytes (at most " +
                   std::to_string(kMaxMetadataLineBytes) + ")");
        if (line_no - 1 > kMaxMetadataLines)
          fail(path, line_no, 1,
               "more than " + std::to_string(kMaxMetadataLines) +
                   " metadata lines ('# key=value'); a strategy has about 20");
        const auto eq = line.find('=');
        if (eq == std::string::npos || line.size() < 3 || line[1] != ' ')
          fail(path, line_no, 1, "metadata line must be '# key=value'");
        st.meta[line.substr(2, eq - 2)] = line.substr(eq + 1);
        continue;
      }
      if (line != kHeader)
        fail(path, line_no, 1, "wrong header: expected '" + std::string(kHeader) + "'");
      seen_header = true;
      continue;
    }
    if (line.empty()) continue;
    try {
      st.samples.push_back(parse_row(line, path, line_no));
    } catch (const InputError&) {
      if (complete) throw;
      // A crash can cut the last row mid-write: everything before it is good.
      if (warning)
        *warning =
            path + ":" + std::to_string(line_no) + ": incomplete last row ignored (cut mid-write)";
    }
  }
  if (!seen_magic) fail(path, 1, 1, "empty file, not a pushbench strategy");
  if (!seen_header) fail(path, line_no, 1, "missing header line '" + std::string(kHeader) + "'");
  return st;
}

void save_strategy(const PushStrategy& st, const std::string& path) {
  write_file_atomically(path, format_strategy(st));
}

StrategyWriter::StrategyWriter(const std::string& path,
                               const std::map<std::string, std::string>& meta, bool sync)
    : out_(path, true, sync) {
  out_.write(header_text(meta));
}

std::unique_ptr<StrategyWriter> StrategyWriter::append_to(const std::string& path, bool sync) {
  return std::unique_ptr<StrategyWriter>(new StrategyWriter(path, sync, 0));
}

StrategyWriter::~StrategyWriter() = default;

void StrategyWriter::append(const PushSample& s) { out_.write(format_sample(s) + "\n"); }

std::string collection_of(const std::map<std::string, std::string>& meta) {
  const auto it = meta.find("collection");
  return it == meta.end() ? "random" : it->second;
}

}  // namespace pushbench
