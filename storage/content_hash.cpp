#include "storage/content_hash.hpp"

#include <openssl/evp.h>

#include <array>
#include <memory>
#include <stdexcept>

namespace pitwall::storage {

namespace {

// One SHA-256 computation (RAII over OpenSSL's context), fed in pieces.
class Sha256 {
 public:
  Sha256() : ctx_(EVP_MD_CTX_new(), &EVP_MD_CTX_free) {
    if (!ctx_ || EVP_DigestInit_ex(ctx_.get(), EVP_sha256(), nullptr) != 1) fail();
  }
  void update(std::string_view bytes) {
    if (!bytes.empty() && EVP_DigestUpdate(ctx_.get(), bytes.data(), bytes.size()) != 1) fail();
  }
  std::string hex() {
    std::array<unsigned char, EVP_MAX_MD_SIZE> digest{};
    unsigned int length = 0;
    if (EVP_DigestFinal_ex(ctx_.get(), digest.data(), &length) != 1) fail();
    static const char* digits = "0123456789abcdef";
    std::string out;
    out.reserve(2 * length);
    for (unsigned int i = 0; i < length; ++i) {
      out.push_back(digits[digest[i] >> 4]);
      out.push_back(digits[digest[i] & 0xf]);
    }
    return out;
  }

 private:
  [[noreturn]] static void fail() { throw std::runtime_error("sha256: OpenSSL digest failed"); }
  std::unique_ptr<EVP_MD_CTX, decltype(&EVP_MD_CTX_free)> ctx_;
};

}  // namespace

std::string sha256Hex(std::string_view bytes) {
  Sha256 sha;
  sha.update(bytes);
  return sha.hex();
}

std::string canonicalTextSha256(std::string_view bytes) {
  Sha256 sha;
  std::string out;  // the canonical bytes, hashed 64 KiB at a time
  out.reserve(1u << 16);
  std::string pending_blanks;  // spaces, tabs and CRs since the last other character
  std::size_t pending_newlines = 0;
  for (const char c : bytes) {
    if (c == ' ' || c == '\t' || c == '\r') {
      pending_blanks.push_back(c);
    } else if (c == '\n') {
      pending_blanks.clear();  // they ended a line
      ++pending_newlines;
    } else {
      out.append(pending_newlines, '\n');
      out += pending_blanks;
      out.push_back(c);
      pending_blanks.clear();
      pending_newlines = 0;
      if (out.size() >= (1u << 16)) {
        sha.update(out);
        out.clear();
      }
    }
  }
  sha.update(out);  // what is still pending ends the file: dropped
  return sha.hex();
}

}  // namespace pitwall::storage
