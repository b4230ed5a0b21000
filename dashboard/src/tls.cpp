#include "tls.hpp"

#include <openssl/err.h>
#include <openssl/pem.h>
#include <openssl/ssl.h>
#include <openssl/x509.h>

#include <cerrno>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <fstream>

#include "irpos/dashboard/dashboard.hpp"

namespace irpos::dashboard {
namespace {

namespace fs = std::filesystem;
namespace ssl = boost::asio::ssl;

constexpr const char* kCertKey = "dashboard.tls_cert";
constexpr const char* kKeyKey = "dashboard.tls_key";

struct BioFree {
  void operator()(BIO* b) const { BIO_free(b); }
};
struct X509Free {
  void operator()(X509* x) const { X509_free(x); }
};
struct KeyFree {
  void operator()(EVP_PKEY* k) const { EVP_PKEY_free(k); }
};

// "" when `p` can be opened for reading, else why not.
std::string readProblem(const std::string& key, const std::string& p) {
  if (p.empty()) return std::string(key) + ": empty (set both tls_cert and tls_key, or neither)";
  std::error_code ec;
  const auto st = fs::status(p, ec);
  if (ec || !fs::exists(st)) return std::string(key) + ": missing file " + p;
  if (!fs::is_regular_file(st)) return std::string(key) + ": " + p + " is not a file";
  std::ifstream in(p, std::ios::binary);
  if (!in) return std::string(key) + ": cannot read " + p + ": " + std::strerror(errno);
  return "";
}

// A time as "YYYY-MM-DD HH:MM:SS UTC".
std::string formatTime(const ASN1_TIME* t) {
  std::tm tm{};
  if (ASN1_TIME_to_tm(t, &tm) != 1) return "(unreadable date)";
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%d %H:%M:%S UTC", &tm);
  return buf;
}

// Never prompt on the terminal for a passphrase: an encrypted key is simply unreadable.
int noPassphrase(char*, int, int, void*) {
  return -1;
}

// The certificate's validity at `now`: "" or why not.
std::string validityProblem(const std::string& p, std::time_t now) {
  const std::unique_ptr<BIO, BioFree> bio(BIO_new_file(p.c_str(), "r"));
  const std::unique_ptr<X509, X509Free> cert(
      bio ? PEM_read_bio_X509(bio.get(), nullptr, noPassphrase, nullptr) : nullptr);
  ERR_clear_error();
  if (!cert) return std::string(kCertKey) + ": " + p + " is not a PEM certificate";
  const ASN1_TIME* not_before = X509_get0_notBefore(cert.get());
  const ASN1_TIME* not_after = X509_get0_notAfter(cert.get());
  if (X509_cmp_time(not_after, &now) < 0) {
    return std::string(kCertKey) + ": certificate " + p + " expired on " + formatTime(not_after);
  }
  if (X509_cmp_time(not_before, &now) > 0) {
    return std::string(kCertKey) + ": certificate " + p + " is not valid before " +
           formatTime(not_before);
  }
  return "";
}

// Loads both files into `ctx`: "" or the first problem.
std::string load(ssl::context& ctx, const std::string& cert_file, const std::string& key_file,
                 std::time_t now) {
  if (auto p = readProblem(kCertKey, cert_file); !p.empty()) return p;
  if (auto p = readProblem(kKeyKey, key_file); !p.empty()) return p;
  if (auto p = validityProblem(cert_file, now); !p.empty()) return p;
  boost::system::error_code ec;
  ctx.use_certificate_chain_file(cert_file, ec);
  if (ec) return std::string(kCertKey) + ": " + cert_file + " is not a PEM certificate chain";
  // The key read here (not by SSL_CTX_use_PrivateKey_file, which refuses a foreign key with
  // the same error as a garbage one), so the two problems get their own message.
  const std::unique_ptr<BIO, BioFree> bio(BIO_new_file(key_file.c_str(), "r"));
  const std::unique_ptr<EVP_PKEY, KeyFree> key(
      bio ? PEM_read_bio_PrivateKey(bio.get(), nullptr, noPassphrase, nullptr) : nullptr);
  ERR_clear_error();
  if (!key) {
    return std::string(kKeyKey) + ": cannot read private key " + key_file +
           " (not an unencrypted PEM private key)";
  }
  const bool matches =
      X509_check_private_key(SSL_CTX_get0_certificate(ctx.native_handle()), key.get()) == 1 &&
      SSL_CTX_use_PrivateKey(ctx.native_handle(), key.get()) == 1;
  ERR_clear_error();
  if (!matches) {
    return std::string(kKeyKey) + ": private key " + key_file + " does not belong to certificate " +
           cert_file;
  }
  return "";
}

std::shared_ptr<ssl::context> newContext() {
  auto ctx = std::make_shared<ssl::context>(ssl::context::tls_server);
  ctx->set_options(ssl::context::default_workarounds | ssl::context::no_sslv2 |
                   ssl::context::no_sslv3 | ssl::context::no_tlsv1 | ssl::context::no_tlsv1_1 |
                   ssl::context::single_dh_use);
  return ctx;
}

}  // namespace

std::string tlsProblem(const std::string& cert_file, const std::string& key_file,
                       std::chrono::system_clock::time_point now) {
  const auto ctx = newContext();
  return load(*ctx, cert_file, key_file, std::chrono::system_clock::to_time_t(now));
}

std::shared_ptr<ssl::context> makeTlsContext(const std::string& cert_file,
                                             const std::string& key_file) {
  auto ctx = newContext();
  const auto problem = load(*ctx, cert_file, key_file,
                            std::chrono::system_clock::to_time_t(std::chrono::system_clock::now()));
  if (!problem.empty()) throw DashboardConfigError(problem);
  return ctx;
}

}  // namespace irpos::dashboard
