#pragma once
// CurveKeys: ZeroMQ CURVE key pairs (Curve25519, written as 40-character Z85 text) and the text
// files they live in (docs/deploy.md, "Key files"):
//   NAME.key  (mode 0600)   public-key = <40 Z85>\nsecret-key = <40 Z85>\n   ("#" lines are comments)
//   NAME.pub                public-key = <40 Z85>\n
// An allow-list is any number of public keys, one a line, bare or as "public-key = KEY" lines, so
// client .pub files can simply be concatenated. Errors are base::FileError ("FILE: reason").
#include <string>
#include <string_view>
#include <vector>

namespace aspace::stream {

struct CurveKeyPair {
  std::string public_key;  ///< 40 characters of Z85
  std::string secret_key;  ///< 40 characters of Z85
};

class CurveKeys {
 public:
  /// A fresh key pair (zmq_curve_keypair; libsodium's random source). Throws std::runtime_error
  /// when this libzmq has no CURVE.
  static CurveKeyPair generate();
  /// Whether `text` is a 40-character Z85 key that decodes to 32 bytes.
  static bool isKey(std::string_view text);
  /// The public key of a secret key (zmq_curve_public).
  static std::string publicOf(std::string_view secret_key);

  /// Writes BASE.key (mode 0600, created anew: an existing file is refused) and BASE.pub.
  static void write(const std::string& base, const CurveKeyPair& pair);
  /// Reads a .key file; refuses a file others may read (mode & 077) and a secret whose public key
  /// is not the one written beside it.
  static CurveKeyPair readSecret(const std::string& path);
  /// A public key given as its 40 characters, or the path of a .pub (or .key) file holding one.
  static std::string readPublic(const std::string& key_or_path);
  /// Every public key of an allow-list file (at least one).
  static std::vector<std::string> readAllowList(const std::string& path);

  // The parsers behind the read functions, on a file's text (`path` names it in errors). Refused
  // with base::FileError: an empty or binary text (a control byte), a line over 1024 characters,
  // and what the read functions refuse. Files are bounded before reading: 16 KiB for a key or
  // public key file, 1 MiB for an allow-list; FIFOs, devices and directories are refused unread.
  static CurveKeyPair parseSecret(std::string_view text, const std::string& path);
  static std::string parsePublic(std::string_view text, const std::string& path);
  static std::vector<std::string> parseAllowList(std::string_view text, const std::string& path);
};

}  // namespace aspace::stream
