// ports/linux/sim/lockstep_host.cpp — see lockstep_host.hpp.
#include "sim/lockstep_host.hpp"

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <thread>

#include <fcntl.h>
#include <poll.h>
#include <spawn.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/un.h>
#include <sys/wait.h>
#include <unistd.h>

#include "app/application.hpp"
#include "core/crc.hpp"
#include "lockstep/lockstep.hpp"
#include "lockstep_board/lockstep_board.hpp"
#include "platform/ram_flash.hpp"
#include "slcan/slcan.hpp"
#include "slcan/slcan_codec.hpp"

extern char** environ;

namespace ftskill::sim {

std::string format_board_frame(std::uint64_t time_us, const CanFrame& frame) {
  char buffer[64];
  int n = frame.extended ? std::snprintf(buffer, sizeof buffer, "%llu %08X#", static_cast<unsigned long long>(time_us),
                                         static_cast<unsigned>(frame.id))
                         : std::snprintf(buffer, sizeof buffer, "%llu %03X#", static_cast<unsigned long long>(time_us),
                                         static_cast<unsigned>(frame.id));
  std::string s(buffer, static_cast<std::size_t>(n));
  if (frame.remote) {
    s += "R" + std::to_string(frame.dlc);
    return s;
  }
  for (std::uint8_t i = 0; i < frame.dlc && i < CanFrame::kMaxDlc; ++i) {
    std::snprintf(buffer, sizeof buffer, "%02X", frame.data[i]);
    s += buffer;
  }
  return s;
}

namespace {

const char* lockstep_error_name(int code) {
  switch (code) {
    case 1: return "malformed";
    case 2: return "overlong";
    case 3: return "clock backwards";
    case 4: return "frames full";
    case 5: return "samples full";
    case 6: return "cell too late or refused";
    case 7: return "flash too late";
    case 8: return "flash range";
    case 9: return "flash check failed";
  }
  return "unknown";
}

}  // namespace

// ---- LockstepHost -------------------------------------------------------------------------------

LockstepHost::LockstepHost(BoardStream& board, int answer_timeout_ms) : board_(board), timeout_ms_(answer_timeout_ms) {}

void LockstepHost::flash(std::uint32_t offset, const std::uint8_t* data, std::size_t len) {
  if (tick_sent_ || ended_) throw std::runtime_error(board_.name() + ": the flash is written before the first tick");
  const std::uint32_t crc = ftskill::crc32(data, len);
  char line[lockstep::kMaxLine];
  std::string lines(line, lockstep::encode_flash_header(offset, static_cast<std::uint32_t>(len), crc, line, sizeof line));
  for (std::size_t at = 0; at < len; at += lockstep::kFlashChunkBytes) {
    const std::size_t n = std::min(lockstep::kFlashChunkBytes, len - at);
    lines.append(line, lockstep::encode_flash_chunk(data + at, n, line, sizeof line));
  }
  const std::string answer(line, lockstep::encode_flash_header(offset, static_cast<std::uint32_t>(len), crc, line,
                                                               sizeof line) - 1);
  wait_open();
  counters_.bytes_to_board += lines.size();
  board_.write(lines);
  for (;;) {
    const std::string l = next_line();
    if (l == answer) break;
    if (!l.empty() && l[0] == 'E') {
      const int code = static_cast<int>(std::strtol(l.c_str() + 1, nullptr, 16));
      throw std::runtime_error(board_.name() + ": the board refused the flash transfer of " + std::to_string(len) +
                               " bytes at " + std::to_string(offset) + ": " + l + " (" + lockstep_error_name(code) + ")");
    }
    ++counters_.other_lines;
  }
  ++counters_.flash_transfers;
  counters_.flash_bytes += len;
}

void LockstepHost::flash_image(const std::vector<std::uint8_t>& image) {
  for (const FlashRun& run : flash_runs(image)) flash(run.offset, run.bytes.data(), run.bytes.size());
}

std::vector<FlashRun> flash_runs(const std::vector<std::uint8_t>& image) {
  constexpr std::size_t kUnit = 4, kMaxGap = 4 * lockstep::kFlashChunkBytes;
  auto programmed = [&](std::size_t at) {
    for (std::size_t i = at; i < at + kUnit && i < image.size(); ++i) {
      if (image[i] != 0xFF) return true;
    }
    return false;
  };
  std::vector<std::uint8_t> padded = image;
  padded.resize((image.size() + kUnit - 1) / kUnit * kUnit, 0xFF);
  std::vector<FlashRun> runs;
  std::size_t at = 0;
  while (at < padded.size()) {
    if (!programmed(at)) {
      at += kUnit;
      continue;
    }
    std::size_t end = at + kUnit, gap = 0;  // end: past the last programmed unit of the run
    for (std::size_t u = end; u < padded.size() && gap <= kMaxGap; u += kUnit) {
      if (programmed(u)) {
        end = u + kUnit;
        gap = 0;
      } else {
        gap += kUnit;
      }
    }
    runs.push_back({static_cast<std::uint32_t>(at), std::vector<std::uint8_t>(padded.begin() + at, padded.begin() + end)});
    at = end;
  }
  return runs;
}

std::vector<std::uint8_t> kb_provisioning_flash(const kb::KnowledgeBase& base) {
  // The lockstep board's geometry (ports/lockstep_board): the image is laid out as that board's
  // flash would hold it.
  std::vector<std::uint8_t> bytes(lockstep::kFlashSize);
  RamFlash flash(bytes.data(), lockstep::kFlashBlocks, lockstep::kFlashBlockSize, lockstep::kFlashProgramUnit);
  if (!ok(nnc::write_kb_provisioning_image(flash, base))) {
    throw std::runtime_error("the knowledge base does not fit the lockstep board's flash");
  }
  return bytes;
}

void LockstepHost::send_cell(const CellParameters& cell) {
  char text[kCellTextMax];
  const std::size_t n = encode_cell_parameters(cell, text, sizeof text);
  if (n == 0) throw std::runtime_error("cell record does not encode");
  send_line("K" + std::string(text, n));
}

void LockstepHost::send_line(const std::string& line) {
  RawGaugeSample sample;
  if (!line.empty() && line[0] == 'G' && lockstep::decode_sample(line.c_str(), line.size(), sample)) {
    queue_sample(sample);
    return;
  }
  if (!line.empty() && line[0] == 'g' && sample_sent_ &&
      lockstep::decode_short_sample(line.c_str(), line.size(), last_sequence_, sample)) {
    queue_sample(sample);
    return;
  }
  out_ += line;
  out_ += '\r';
  if (!line.empty() && (line[0] == 'G' || line[0] == 'g')) ++counters_.samples_in;
  if (!line.empty() && (line[0] == 't' || line[0] == 'T' || line[0] == 'r' || line[0] == 'R')) ++counters_.frames_in;
}

void LockstepHost::queue_frame(const CanFrame& frame) {
  char line[slcan::kMaxLine + 1];
  const std::size_t n = slcan::format_frame(frame, line, sizeof line);
  if (n == 0) throw std::runtime_error("a robot frame does not encode as SLCAN");
  out_.append(line, n);
  ++counters_.frames_in;
}

void LockstepHost::queue_sample(const RawGaugeSample& sample) {
  char line[lockstep::kMaxLine];
  std::size_t n = sample_sent_ ? lockstep::encode_short_sample(sample, last_sequence_, line, sizeof line) : 0;
  if (n != 0) {
    ++counters_.short_samples;
  } else {
    n = lockstep::encode_sample(sample, line, sizeof line);
  }
  if (n == 0) throw std::runtime_error("a gauge sample does not encode (channels 1..8)");
  out_.append(line, n);
  ++counters_.samples_in;
  sample_sent_ = true;
  last_sequence_ = sample.sequence;
}

std::string LockstepHost::next_line() {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::milliseconds(timeout_ms_);
  for (;;) {
    const std::size_t cr = in_.find('\r');
    if (cr != std::string::npos) {
      std::string line = in_.substr(0, cr);
      in_.erase(0, cr + 1);
      // A BEL-terminated reply or a stray newline is not part of a line.
      while (!line.empty() && (line[0] == '\n' || line[0] == '\a')) line.erase(0, 1);
      return line;
    }
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - std::chrono::steady_clock::now());
    if (left.count() <= 0 || !board_.read_some(in_, static_cast<int>(left.count()))) {
      if (in_.find('\r') != std::string::npos) continue;
      throw std::runtime_error(board_.name() + ": no answer within " + std::to_string(timeout_ms_) + " ms");
    }
  }
}


const std::vector<CanFrame>& LockstepHost::tick(std::uint64_t time_us) {
  if (ended_) throw std::runtime_error(board_.name() + ": tick after the end of the session");
  char line[32];
  std::size_t n = 0;
  if (tick_sent_ && last_tick_us_ <= ~std::uint64_t{0} - lockstep::kTickStepUs &&
      time_us == last_tick_us_ + lockstep::kTickStepUs) {
    n = lockstep::encode_next_tick(line, sizeof line);
    ++counters_.short_ticks;
  } else {
    n = lockstep::encode_tick(time_us, line, sizeof line);
  }
  out_.append(line, n);
  tick_sent_ = true;
  last_tick_us_ = time_us;
  counters_.bytes_to_board += out_.size();
  wait_open();
  board_.write(out_);
  out_.clear();
  tick_frames_.clear();
  std::string refused;
  for (;;) {
    const std::string l = next_line();
    if (l.empty()) {
      ++counters_.other_lines;
      continue;
    }
    const char c = l[0];
    if (c == 't' || c == 'T' || c == 'r' || c == 'R') {
      CanFrame f;
      const slcan::ParseResult r = slcan::parse_frame(l.c_str(), l.size(), f);
      if (r != slcan::ParseResult::kOk) {
        throw std::runtime_error(board_.name() + ": unreadable frame line '" + l + "' (" + slcan::to_string(r) + ")");
      }
      tick_frames_.push_back(f);
      ++counters_.frames_out;
    } else if (c == '@') {
      std::uint64_t t = 0;
      if (!lockstep::decode_tick(l.c_str(), l.size(), t) || t != time_us) {
        throw std::runtime_error(board_.name() + ": answer '" + l + "' to the tick at " + std::to_string(time_us) + " us");
      }
      break;
    } else if (c == 'E') {
      const int code = static_cast<int>(std::strtol(l.c_str() + 1, nullptr, 16));
      refused += (refused.empty() ? "" : ", ") + l + " (" + lockstep_error_name(code) + ")";
    } else {
      ++counters_.other_lines;
    }
  }
  ++counters_.ticks;
  if (!refused.empty()) {
    throw std::runtime_error(board_.name() + ": the board refused lines before the tick at " + std::to_string(time_us) +
                             " us: " + refused);
  }
  return tick_frames_;
}

void LockstepHost::wait_open() {
  // A USART drops what arrives before it is enabled: nothing goes out before the board's SLCAN
  // opening ("C", "S6", "O"), which it writes once its link is up.
  while (!opened_) {
    const std::string l = next_line();
    ++counters_.other_lines;
    if (l == "O") opened_ = true;
  }
}

void LockstepHost::end() {
  if (ended_) return;
  wait_open();
  out_ += "X\r";
  board_.write(out_);
  out_.clear();
  for (;;) {
    const std::string l = next_line();
    if (l == "X") break;
    if (!l.empty() && (l[0] == 't' || l[0] == 'T')) ++counters_.frames_out;
  }
  ended_ = true;
}

// ---- the board as the host build ----------------------------------------------------------------

namespace {

// Both directions of the in-memory link, as the board's SerialPort.
class BytePipe final : public SerialPort {
 public:
  std::size_t write(const std::uint8_t* data, std::size_t len) override {
    from_board.append(reinterpret_cast<const char*>(data), len);
    return len;
  }
  std::size_t read(std::uint8_t* out, std::size_t max) override {
    std::size_t n = to_board.size() - pos;
    if (n > max) n = max;
    std::memcpy(out, to_board.data() + pos, n);
    pos += n;
    if (pos == to_board.size()) {
      to_board.clear();
      pos = 0;
    }
    return n;
  }
  bool input_left() const { return pos < to_board.size(); }

  std::string to_board;
  std::size_t pos = 0;
  std::string from_board;
};

class StringConsole final : public SerialPort {
 public:
  std::size_t write(const std::uint8_t* data, std::size_t len) override {
    text.append(reinterpret_cast<const char*>(data), len);
    return len;
  }
  std::size_t read(std::uint8_t*, std::size_t) override { return 0; }
  std::string text;
};

// The lockstep board (ports/lockstep_board: the loop the QEMU image runs), in this process.
class InProcessBoard final : public BoardStream {
 public:
  InProcessBoard() : board_(std::make_unique<lockstep::LockstepBoard>(pipe_, console_)) { board_->start(); }

  void write(const std::string& bytes) override { pipe_.to_board += bytes; }

  bool read_some(std::string& into, int) override {
    run();
    if (pipe_.from_board.empty()) return false;
    into += pipe_.from_board;
    pipe_.from_board.clear();
    return true;
  }
  std::string name() const override { return "host board"; }
  std::string console() const override { return console_.text; }

 private:
  // The board's main loop, until it has used up its input.
  void run() {
    for (int guard = 0; guard < 1000000; ++guard) {
      const lockstep::LockstepLink::Event e = board_->serve();
      if (e == lockstep::LockstepLink::Event::kEnd) (void)board_->answer_end();
      if (e == lockstep::LockstepLink::Event::kNone && !pipe_.input_left()) return;
    }
  }

  BytePipe pipe_;
  StringConsole console_;
  std::unique_ptr<lockstep::LockstepBoard> board_;  // after the pipe and console it writes to
};

// ---- the board as the QEMU image ----------------------------------------------------------------

bool is_file(const std::string& path) {
  struct stat st {};
  return ::stat(path.c_str(), &st) == 0 && S_ISREG(st.st_mode);
}

std::string find_in_path(const std::string& program) {
  const char* path = std::getenv("PATH");
  std::stringstream ss(path != nullptr ? path : "/usr/bin:/bin");
  std::string dir;
  while (std::getline(ss, dir, ':')) {
    const std::string p = (dir.empty() ? "." : dir) + "/" + program;
    if (::access(p.c_str(), X_OK) == 0) return p;
  }
  return "";
}

std::string read_text(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

class QemuBoard final : public BoardStream {
 public:
  explicit QemuBoard(const std::string& image) : image_(image) {
    if (!is_file(image)) {
      throw std::runtime_error("qemu: no board image " + image +
                               " (build the lockstep image: cmake --preset qemu && cmake --build --preset qemu, or "
                               "give --target qemu:IMAGE or $FTSKILL_QEMU_IMAGE)");
    }
    const std::string qemu = find_in_path("qemu-system-arm");
    if (qemu.empty()) throw std::runtime_error("qemu: qemu-system-arm not found on PATH (apt-get install qemu-system-arm)");
    char dir_template[] = "/tmp/ftskill-qemu-XXXXXX";
    if (::mkdtemp(dir_template) == nullptr) throw std::runtime_error("qemu: cannot create a temporary directory");
    dir_ = dir_template;
    socket_path_ = dir_ + "/link.sock";
    console_path_ = dir_ + "/console.txt";
    std::vector<std::string> args = {qemu, "-M", "netduinoplus2", "-nographic", "-monitor", "none",
                                     "-serial", "file:" + console_path_,
                                     "-chardev", "socket,id=link,path=" + socket_path_ + ",server=on,wait=on",
                                     "-serial", "chardev:link",
                                     "-icount", "shift=0",
                                     "-semihosting-config", "enable=on,target=native",
                                     "-kernel", image};
    std::vector<char*> argv;
    for (std::string& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    const std::string log = dir_ + "/qemu.log";
    posix_spawn_file_actions_addopen(&actions, 0, "/dev/null", O_RDONLY, 0);
    posix_spawn_file_actions_addopen(&actions, 1, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    posix_spawn_file_actions_adddup2(&actions, 1, 2);
    const int rc = posix_spawn(&pid_, qemu.c_str(), &actions, nullptr, argv.data(), environ);
    posix_spawn_file_actions_destroy(&actions);
    if (rc != 0) throw std::runtime_error("qemu: cannot start " + qemu + ": " + std::strerror(rc));
    connect_link();
  }

  ~QemuBoard() override {
    if (fd_ >= 0) ::close(fd_);
    if (pid_ > 0) {
      // After X the image exits by itself (semihosting); otherwise, or if it hangs, end it.
      for (int i = 0; i < 100 && !exited(); ++i) std::this_thread::sleep_for(std::chrono::milliseconds(20));
      if (!exited()) {
        ::kill(pid_, SIGTERM);
        int status = 0;
        ::waitpid(pid_, &status, 0);
      }
    }
    if (!dir_.empty() && std::getenv("FTSKILL_KEEP_QEMU_DIR") == nullptr) {
      std::remove(socket_path_.c_str());
      std::remove(console_path_.c_str());
      std::remove((dir_ + "/qemu.log").c_str());
      ::rmdir(dir_.c_str());
    }
  }

  void write(const std::string& bytes) override {
    std::size_t done = 0;
    while (done < bytes.size()) {
      const ssize_t n = ::send(fd_, bytes.data() + done, bytes.size() - done, MSG_NOSIGNAL);
      if (n < 0) {
        if (errno == EINTR) continue;
        throw std::runtime_error(gone("write to the link failed: " + std::string(std::strerror(errno))));
      }
      done += static_cast<std::size_t>(n);
    }
  }

  bool read_some(std::string& into, int timeout_ms) override {
    pollfd p{fd_, POLLIN, 0};
    const int r = ::poll(&p, 1, timeout_ms);
    if (r < 0 && errno != EINTR) throw std::runtime_error(gone("poll failed"));
    if (r <= 0) {
      if (exited()) throw std::runtime_error(gone("QEMU exited"));
      return false;
    }
    char buffer[65536];
    const ssize_t n = ::recv(fd_, buffer, sizeof buffer, 0);
    if (n <= 0) throw std::runtime_error(gone("the link closed"));
    into.append(buffer, static_cast<std::size_t>(n));
    return true;
  }

  std::string name() const override { return "qemu board (" + image_ + ")"; }
  std::string console() const override { return read_text(console_path_); }

 private:
  bool exited() {
    if (reaped_) return true;
    int status = 0;
    const pid_t r = ::waitpid(pid_, &status, WNOHANG);
    if (r == pid_) {
      reaped_ = true;
      exit_status_ = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
    }
    return reaped_;
  }

  std::string gone(const std::string& what) {
    exited();
    std::string m = "qemu board: " + what;
    if (reaped_) m += " (exit status " + std::to_string(exit_status_) + ")";
    const std::string log = read_text(dir_ + "/qemu.log");
    if (!log.empty()) m += "\nqemu: " + log;
    std::string con = read_text(console_path_);
    if (con.size() > 2000) con = con.substr(con.size() - 2000);
    if (!con.empty()) m += "\nboard console (end):\n" + con;
    return m;
  }

  void connect_link() {
    sockaddr_un addr{};
    addr.sun_family = AF_UNIX;
    std::snprintf(addr.sun_path, sizeof addr.sun_path, "%s", socket_path_.c_str());
    for (int attempt = 0; attempt < 500; ++attempt) {
      if (exited()) throw std::runtime_error(gone("QEMU ended before the link connected"));
      fd_ = ::socket(AF_UNIX, SOCK_STREAM, 0);
      if (fd_ < 0) throw std::runtime_error("qemu: socket(): " + std::string(std::strerror(errno)));
      if (::connect(fd_, reinterpret_cast<const sockaddr*>(&addr), sizeof addr) == 0) return;
      ::close(fd_);
      fd_ = -1;
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    throw std::runtime_error(gone("cannot connect to the link socket " + socket_path_));
  }

  std::string image_;
  std::string dir_, socket_path_, console_path_;
  pid_t pid_ = -1;
  int fd_ = -1;
  bool reaped_ = false;
  int exit_status_ = 0;
};

std::string executable_dir() {
  char buffer[4096];
  const ssize_t n = ::readlink("/proc/self/exe", buffer, sizeof buffer - 1);
  if (n <= 0) return ".";
  std::string p(buffer, static_cast<std::size_t>(n));
  const auto slash = p.rfind('/');
  return slash == std::string::npos ? "." : p.substr(0, slash);
}

}  // namespace

std::string default_qemu_image() {
  const char* env = std::getenv("FTSKILL_QEMU_IMAGE");
  if (env != nullptr && *env != '\0') return env;
  const std::string name = "ftskill-netduinoplus2-lockstep.elf";
  const std::string bin = executable_dir();                 // .../build/host/bin
  const std::string beside_build = bin + "/../../qemu/bin/" + name;  // .../build/qemu/bin
  if (is_file(beside_build)) return beside_build;
  if (is_file(bin + "/" + name)) return bin + "/" + name;
  return beside_build;  // named in the error message when it is missing
}

std::unique_ptr<BoardStream> make_board(const std::string& target) {
  if (target == "host") return std::make_unique<InProcessBoard>();
  if (target == "qemu") return std::make_unique<QemuBoard>(default_qemu_image());
  if (target.rfind("qemu:", 0) == 0 && target.size() > 5) return std::make_unique<QemuBoard>(target.substr(5));
  throw std::invalid_argument("unknown board target '" + target + "' (host, qemu or qemu:IMAGE)");
}

}  // namespace ftskill::sim
