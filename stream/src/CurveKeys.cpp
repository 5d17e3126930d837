#include "aspace/stream/CurveKeys.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>
#include <zmq.h>

#include <array>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <stdexcept>

#include "aspace/base/RegularFile.h"

namespace aspace::stream {

namespace {

constexpr std::uint64_t kMaxAllowListBytes = 1 << 20;  // an allow-list of ~15 000 keys
constexpr std::uint64_t kMaxKeyFileBytes = 16 << 10;    // a key pair with room for comments
constexpr std::size_t kMaxLineBytes = 1024;             // a key line is ~53 characters
constexpr std::string_view kSecretWhat = "CURVE key file", kPublicWhat = "CURVE public key file",
                           kAllowWhat = "CURVE allow-list";

// FileError unless `text` is a key file's text: not empty, and text (a key file is lines of Z85 and
// comments; a NUL or another control byte means a binary file was named by mistake).
void checkText(const std::string& path, std::string_view text, std::string_view what) {
  if (text.empty()) throw base::FileError(path, "empty file, expected a " + std::string(what));
  for (std::size_t i = 0; i < text.size(); ++i) {
    const auto c = static_cast<unsigned char>(text[i]);
    if ((c < 0x20 && c != '\n' && c != '\r' && c != '\t') || c == 0x7f) {
      char byte[8];
      std::snprintf(byte, sizeof byte, "0x%02x", c);
      throw base::FileError(path, "not a text file: byte " + std::string(byte) + " at offset " + std::to_string(i) +
                                      " (expected a " + std::string(what) + ")");
    }
  }
}

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t' || s.front() == '\r')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r')) s.remove_suffix(1);
  return s;
}

struct KeyLine {
  std::string name;  // "public-key", "secret-key", or "" for a bare key
  std::string value;
};

// Every non-comment line as name = value (or a bare value); line numbers for errors.
std::vector<std::pair<int, KeyLine>> keyLines(const std::string& path, std::string_view text) {
  std::vector<std::pair<int, KeyLine>> out;
  int number = 0;
  for (std::size_t start = 0; start <= text.size();) {
    const std::size_t end = std::min(text.find('\n', start), text.size());
    const std::string_view line = trim(text.substr(start, end - start));
    start = end + 1;
    ++number;
    if (line.empty()) continue;
    if (line.size() > kMaxLineBytes)
      throw base::FileError(path, "line " + std::to_string(number) + ": " + std::to_string(line.size()) +
                                      " characters, longer than a key line can be (" + std::to_string(kMaxLineBytes) + ")");
    KeyLine k;
    // Z85 uses '#' and '=' too: a line that is a key by itself is a bare key, whatever it starts with.
    if (CurveKeys::isKey(line)) {
      k.value = std::string(line);
    } else if (line.front() == '#') {
      continue;
    } else if (const auto eq = line.find('='); eq != std::string_view::npos) {
      k.name = std::string(trim(line.substr(0, eq)));
      k.value = std::string(trim(line.substr(eq + 1)));
      if (k.name != "public-key" && k.name != "secret-key")
        throw base::FileError(path, "line " + std::to_string(number) + ": unknown field '" + k.name.substr(0, 40) +
                                        "' (expected public-key or secret-key)");
    } else {
      k.value = std::string(line);
    }
    if (!CurveKeys::isKey(k.value))
      throw base::FileError(path, "line " + std::to_string(number) + ": expected a 40-character Z85 CURVE key, found '" +
                                      k.value.substr(0, 48) + "'");
    out.emplace_back(number, std::move(k));
  }
  return out;
}

}  // namespace

CurveKeyPair CurveKeys::generate() {
  std::array<char, 41> pub{}, sec{};
  if (zmq_curve_keypair(pub.data(), sec.data()) != 0)
    throw std::runtime_error(std::string("cannot make a CURVE key pair: ") + zmq_strerror(zmq_errno()) +
                             " (is libzmq built with libsodium? zmq_has(\"curve\") is " +
                             std::to_string(zmq_has("curve")) + ")");
  return {pub.data(), sec.data()};
}

bool CurveKeys::isKey(std::string_view text) {
  if (text.size() != 40) return false;
  const std::string z(text);
  std::array<std::uint8_t, 32> bytes{};
  return zmq_z85_decode(bytes.data(), z.c_str()) != nullptr;
}

std::string CurveKeys::publicOf(std::string_view secret_key) {
  std::array<char, 41> pub{};
  const std::string sec(secret_key);
  if (!isKey(sec) || zmq_curve_public(pub.data(), sec.c_str()) != 0)
    throw std::invalid_argument("not a CURVE secret key");
  return pub.data();
}

void CurveKeys::write(const std::string& base, const CurveKeyPair& pair) {
  auto put = [](const std::string& path, const std::string& text, mode_t mode) {
    // O_EXCL: never overwrite a key (a server's clients hold its public half).
    const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, mode);
    if (fd < 0) throw base::FileError(path, std::string("cannot create: ") + std::strerror(errno));
    ::fchmod(fd, mode);  // whatever the umask
    const bool ok = ::write(fd, text.data(), text.size()) == static_cast<ssize_t>(text.size());
    const bool closed = ::close(fd) == 0;
    if (!ok || !closed) throw base::FileError(path, std::string("cannot write: ") + std::strerror(errno));
  };
  put(base + ".key",
      "# aspace CURVE key pair (ZeroMQ Z85). Secret: keep this file to its owner (mode 0600).\n"
      "public-key = " + pair.public_key + "\nsecret-key = " + pair.secret_key + "\n",
      0600);
  put(base + ".pub", "# aspace CURVE public key (ZeroMQ Z85): give it to peers and allow-lists.\npublic-key = " +
                         pair.public_key + "\n",
      0644);
}

CurveKeyPair CurveKeys::readSecret(const std::string& path) {
  const base::RegularFile file(path);
  struct stat st {};
  if (::fstat(file.fd(), &st) == 0 && (st.st_mode & 077) != 0)
    throw base::FileError(path, "secret key file may be read by others (mode " + std::to_string((st.st_mode >> 6) & 7) +
                                    std::to_string((st.st_mode >> 3) & 7) + std::to_string(st.st_mode & 7) +
                                    "): chmod 600 it");
  return parseSecret(file.readAll(kMaxKeyFileBytes, kSecretWhat), path);
}

CurveKeyPair CurveKeys::parseSecret(std::string_view text, const std::string& path) {
  checkText(path, text, kSecretWhat);
  CurveKeyPair pair;
  for (const auto& [line, k] : keyLines(path, text)) {
    if (k.name == "secret-key") pair.secret_key = k.value;
    else if (k.name == "public-key") pair.public_key = k.value;
    else throw base::FileError(path, "line " + std::to_string(line) + ": a bare key; expected 'secret-key = KEY'");
  }
  if (pair.secret_key.empty()) throw base::FileError(path, "no 'secret-key = KEY' line (is it a .pub file?)");
  const std::string derived = publicOf(pair.secret_key);
  if (!pair.public_key.empty() && pair.public_key != derived)
    throw base::FileError(path, "public-key is not the public half of secret-key");
  pair.public_key = derived;
  return pair;
}

std::string CurveKeys::readPublic(const std::string& key_or_path) {
  if (isKey(key_or_path)) return key_or_path;
  return parsePublic(base::RegularFile::read(key_or_path, kMaxKeyFileBytes, kPublicWhat), key_or_path);
}

std::string CurveKeys::parsePublic(std::string_view text, const std::string& path) {
  checkText(path, text, kPublicWhat);
  for (const auto& [line, k] : keyLines(path, text))
    if (k.name != "secret-key") return k.value;
  throw base::FileError(path, "no public key (expected a 'public-key = KEY' line, or the 40-character key itself)");
}

std::vector<std::string> CurveKeys::readAllowList(const std::string& path) {
  return parseAllowList(base::RegularFile::read(path, kMaxAllowListBytes, kAllowWhat), path);
}

std::vector<std::string> CurveKeys::parseAllowList(std::string_view text, const std::string& path) {
  checkText(path, text, kAllowWhat);
  std::vector<std::string> keys;
  for (const auto& [line, k] : keyLines(path, text)) {
    if (k.name == "secret-key")
      throw base::FileError(path, "line " + std::to_string(line) + ": a secret key in an allow-list (give the .pub files)");
    keys.push_back(k.value);
  }
  if (keys.empty()) throw base::FileError(path, "no public keys (one a line, bare or as 'public-key = KEY')");
  return keys;
}

}  // namespace aspace::stream
