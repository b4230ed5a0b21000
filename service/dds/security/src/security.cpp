#include "irpos/dds/security.hpp"

#include <openssl/err.h>
#include <openssl/pem.h>
#include <openssl/pkcs7.h>
#include <openssl/x509.h>
#include <openssl/x509_vfy.h>
#include <openssl/x509v3.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <fastdds/dds/domain/qos/DomainParticipantQos.hpp>
#include <fstream>
#include <memory>

namespace irpos::dds::security {

namespace fs = std::filesystem;

namespace {

// OpenSSL objects owned by unique_ptr.
struct BioFree {
  void operator()(BIO* b) const { BIO_free(b); }
};
struct X509Free {
  void operator()(X509* x) const { X509_free(x); }
};
struct KeyFree {
  void operator()(EVP_PKEY* k) const { EVP_PKEY_free(k); }
};
struct Pkcs7Free {
  void operator()(PKCS7* p) const { PKCS7_free(p); }
};
struct StoreFree {
  void operator()(X509_STORE* s) const { X509_STORE_free(s); }
};
using Bio = std::unique_ptr<BIO, BioFree>;
using Cert = std::unique_ptr<X509, X509Free>;
using Key = std::unique_ptr<EVP_PKEY, KeyFree>;
using Pkcs7 = std::unique_ptr<PKCS7, Pkcs7Free>;
using Store = std::unique_ptr<X509_STORE, StoreFree>;

// Never prompt on the terminal for a passphrase: an encrypted key is simply unreadable here
// (Fast DDS reads key.pem without one too).
int noPassphrase(char*, int, int, void*) {
  return -1;
}

// "" when `p` can be opened for reading, else why not.
std::string readProblem(const fs::path& p) {
  std::error_code ec;
  const auto st = fs::status(p, ec);
  if (ec || !fs::exists(st)) return "missing file " + p.string();
  if (!fs::is_regular_file(st)) return p.string() + " is not a file";
  std::ifstream in(p, std::ios::binary);
  if (!in) return "cannot read " + p.string() + ": " + std::strerror(errno);
  return "";
}

Bio openFile(const fs::path& p) {
  return Bio(BIO_new_file(p.c_str(), "r"));
}

// A time as "YYYY-MM-DD HH:MM:SS UTC".
std::string formatTime(const ASN1_TIME* t) {
  std::tm tm{};
  if (ASN1_TIME_to_tm(t, &tm) != 1) return "(unreadable date)";
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%d %H:%M:%S UTC", &tm);
  return buf;
}

// Loads a PEM certificate and checks its validity period at `now`; on failure `error` says why.
Cert loadCertificate(const fs::path& p, std::time_t now, std::string& error) {
  if (error = readProblem(p); !error.empty()) return nullptr;
  const Bio bio = openFile(p);
  Cert cert(bio ? PEM_read_bio_X509(bio.get(), nullptr, noPassphrase, nullptr) : nullptr);
  ERR_clear_error();
  if (!cert) {
    error = p.string() + " is not a PEM certificate";
    return nullptr;
  }
  const ASN1_TIME* not_before = X509_get0_notBefore(cert.get());
  const ASN1_TIME* not_after = X509_get0_notAfter(cert.get());
  if (X509_cmp_time(not_after, &now) < 0) {
    error = "certificate " + p.string() + " expired on " + formatTime(not_after);
    return nullptr;
  }
  if (X509_cmp_time(not_before, &now) > 0) {
    error = "certificate " + p.string() + " is not valid before " + formatTime(not_before);
    return nullptr;
  }
  return cert;
}

// True when `cert` is issued and signed by `ca`.
bool signedBy(X509* cert, X509* ca) {
  EVP_PKEY* ca_key = X509_get0_pubkey(ca);
  const bool ok = X509_check_issued(ca, cert) == X509_V_OK && ca_key != nullptr &&
                  X509_verify(cert, ca_key) == 1;
  ERR_clear_error();
  return ok;
}

// Checks an S/MIME signed document (governance.p7s, permissions.p7s) as Fast DDS's
// Access-Permissions plugin does: PKCS7_verify against the permissions CA alone.
std::string checkSigned(const char* what, const fs::path& p, X509* permissions_ca,
                        const fs::path& ca_path, std::time_t now) {
  if (auto problem = readProblem(p); !problem.empty()) return problem;
  const Bio in = openFile(p);
  BIO* content_raw = nullptr;
  const Pkcs7 p7(in ? SMIME_read_PKCS7(in.get(), &content_raw) : nullptr);
  const Bio content(content_raw);
  ERR_clear_error();
  if (!p7) return std::string(what) + " " + p.string() + " is not an S/MIME signed file";
  const Store store(X509_STORE_new());
  const Bio out(BIO_new(BIO_s_mem()));
  if (!store || !out || X509_STORE_add_cert(store.get(), permissions_ca) != 1) {
    return std::string("out of memory checking ") + p.string();
  }
  X509_VERIFY_PARAM_set_time(X509_STORE_get0_param(store.get()), now);
  const bool ok =
      PKCS7_verify(p7.get(), nullptr, store.get(), content.get(), out.get(), PKCS7_TEXT) == 1;
  ERR_clear_error();
  if (!ok) {
    return std::string(what) + " " + p.string() + " is not signed by the permissions CA " +
           ca_path.string() + " (or was changed after signing)";
  }
  return "";
}

bool isAbsoluteRosName(std::string_view name) {
  if (name == "/") return true;
  if (name.size() < 2 || name.front() != '/' || name.back() == '/') return false;
  bool token_start = true;
  for (const char c : name.substr(1)) {
    const bool alpha = (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || c == '_';
    const bool digit = c >= '0' && c <= '9';
    if (c == '/') {
      if (token_start) return false;  // "//"
      token_start = true;
    } else if (alpha || (digit && !token_start)) {
      token_start = false;
    } else {
      return false;
    }
  }
  return true;
}

// A value with the name of the key or variable it came from (for error messages).
template <class T>
struct Sourced {
  T value{};
  std::string source;  // e.g. "dds.security.keystore", "ROS_SECURITY_KEYSTORE", "default"
};

template <class T>
Sourced<T> pick(const std::optional<T>& config, const char* key, const std::optional<T>& env,
                const char* var, T fallback) {
  if (config) return {*config, key};
  if (env) return {*env, var};
  return {std::move(fallback), "default"};
}

}  // namespace

Environment processEnvironment() {
  return [](const char* name) -> std::optional<std::string> {
    const char* v = std::getenv(name);
    if (v == nullptr) return std::nullopt;
    return std::string(v);
  };
}

std::optional<Settings> securityEnvironment(const Environment& env, std::string& error) {
  const auto get = [&](const char* name) -> std::optional<std::string> {
    auto v = env(name);
    if (v && v->empty()) return std::nullopt;
    return v;
  };
  Settings s;
  if (const auto v = get("ROS_SECURITY_ENABLE")) {
    if (*v != "true" && *v != "false") {
      error = "ROS_SECURITY_ENABLE: '" + *v + "' is neither 'true' nor 'false'";
      return std::nullopt;
    }
    s.enable = *v == "true";
  }
  if (const auto v = get("ROS_SECURITY_STRATEGY")) {
    if (*v != "Enforce" && *v != "Permissive") {
      error = "ROS_SECURITY_STRATEGY: '" + *v + "' is neither 'Enforce' nor 'Permissive'";
      return std::nullopt;
    }
    s.strategy = *v == "Enforce" ? Strategy::Enforce : Strategy::Permissive;
  }
  s.keystore = get("ROS_SECURITY_KEYSTORE");
  s.enclave = get("ROS_SECURITY_ENCLAVE_OVERRIDE");
  if (!s.enclave) s.enclave = get("ROS_SECURITY_ENCLAVE");
  return s;
}

EnclaveFiles enclaveFiles(const fs::path& keystore, std::string_view enclave) {
  std::error_code ec;
  fs::path dir = fs::absolute(keystore, ec) / "enclaves";
  if (enclave.size() > 1) dir /= enclave.substr(1);  // "/": the enclaves folder itself (rcl)
  dir = dir.lexically_normal();
  return {dir,
          dir / "identity_ca.cert.pem",
          dir / "cert.pem",
          dir / "key.pem",
          dir / "permissions_ca.cert.pem",
          dir / "governance.p7s",
          dir / "permissions.p7s"};
}

std::string validateEnclave(const EnclaveFiles& f, std::chrono::system_clock::time_point now) {
  const std::time_t t = std::chrono::system_clock::to_time_t(now);
  std::string error;
  const Cert identity_ca = loadCertificate(f.identity_ca, t, error);
  if (!identity_ca) return error;
  const Cert cert = loadCertificate(f.certificate, t, error);
  if (!cert) return error;
  if (!signedBy(cert.get(), identity_ca.get())) {
    return "certificate " + f.certificate.string() + " is not signed by the identity CA " +
           f.identity_ca.string();
  }
  if (auto problem = readProblem(f.private_key); !problem.empty()) return problem;
  const Bio key_bio = openFile(f.private_key);
  const Key key(key_bio ? PEM_read_bio_PrivateKey(key_bio.get(), nullptr, noPassphrase, nullptr)
                        : nullptr);
  ERR_clear_error();
  if (!key) {
    return "cannot read private key " + f.private_key.string() +
           " (not an unencrypted PEM private key)";
  }
  const bool key_matches = X509_check_private_key(cert.get(), key.get()) == 1;
  ERR_clear_error();
  if (!key_matches) {
    return "private key " + f.private_key.string() + " does not belong to certificate " +
           f.certificate.string();
  }
  const Cert permissions_ca = loadCertificate(f.permissions_ca, t, error);
  if (!permissions_ca) return error;
  if (auto e = checkSigned("governance", f.governance, permissions_ca.get(), f.permissions_ca, t);
      !e.empty()) {
    return e;
  }
  return checkSigned("permissions", f.permissions, permissions_ca.get(), f.permissions_ca, t);
}

std::vector<Property> participantProperties(const EnclaveFiles& f) {
  const auto uri = [](const fs::path& p) { return "file://" + p.string(); };
  const std::string pki = "dds.sec.auth.builtin.PKI-DH.";
  const std::string access = "dds.sec.access.builtin.Access-Permissions.";
  return {
      {"dds.sec.auth.plugin", "builtin.PKI-DH"},
      {pki + "identity_ca", uri(f.identity_ca)},
      {pki + "identity_certificate", uri(f.certificate)},
      {pki + "private_key", uri(f.private_key)},
      {"dds.sec.access.plugin", "builtin.Access-Permissions"},
      {access + "permissions_ca", uri(f.permissions_ca)},
      {access + "governance", uri(f.governance)},
      {access + "permissions", uri(f.permissions)},
      {"dds.sec.crypto.plugin", "builtin.AES-GCM-GMAC"},
  };
}

PlanResult planSecurity(const Settings& config, const Environment& env,
                        std::string_view default_enclave,
                        std::chrono::system_clock::time_point now) {
  std::string error;
  const auto from_env = securityEnvironment(env, error);
  if (!from_env) return {std::nullopt, error};
  const auto enable =
      pick(config.enable, "dds.security.enable", from_env->enable, "ROS_SECURITY_ENABLE", false);
  if (!enable.value) return {Plan{}, ""};
  const auto strategy = pick(config.strategy, "dds.security.strategy", from_env->strategy,
                             "ROS_SECURITY_STRATEGY", Strategy::Permissive);
  const bool enforce = strategy.value == Strategy::Enforce;
  // Under Permissive, a missing keystore, enclave or file means "run unsecured" (as rmw does).
  const auto missing = [&](std::string why) -> PlanResult {
    if (enforce) return {std::nullopt, std::move(why) + " (" + strategy.source + ": Enforce)"};
    return {Plan{{}, "", std::move(why) + ": running WITHOUT DDS Security (Permissive)"}, ""};
  };

  const auto keystore = pick(config.keystore, "dds.security.keystore", from_env->keystore,
                             "ROS_SECURITY_KEYSTORE", std::string());
  if (keystore.value.empty()) {
    return missing("security enabled (" + enable.source +
                   ") but no keystore: set dds.security.keystore or ROS_SECURITY_KEYSTORE");
  }
  const auto enclave = pick(config.enclave, "dds.security.enclave", from_env->enclave,
                            "ROS_SECURITY_ENCLAVE_OVERRIDE", std::string(default_enclave));
  if (!isAbsoluteRosName(enclave.value)) {
    return {std::nullopt, enclave.source + ": '" + enclave.value +
                              "' is not an absolute ROS name (e.g. /irpos/v1/service)"};
  }
  std::error_code ec;
  if (!fs::is_directory(keystore.value, ec)) {
    return missing(keystore.source + ": keystore " + keystore.value + " is not a folder");
  }
  const EnclaveFiles files = enclaveFiles(keystore.value, enclave.value);
  if (!fs::is_directory(files.dir, ec)) {
    return missing("enclave " + enclave.value + " (" + enclave.source + "): folder " +
                   files.dir.string() + " not found");
  }
  for (const auto* p : {&files.identity_ca, &files.certificate, &files.private_key,
                        &files.permissions_ca, &files.governance, &files.permissions}) {
    if (!fs::exists(*p, ec))
      return missing("enclave " + enclave.value + ": missing file " + p->string());
  }
  if (auto problem = validateEnclave(files, now); !problem.empty()) {
    return {std::nullopt, "enclave " + enclave.value + ": " + problem};
  }
  return {Plan{participantProperties(files), enclave.value, ""}, ""};
}

void applyPlan(const Plan& plan, eprosima::fastdds::dds::DomainParticipantQos& qos) {
  for (const auto& [name, value] : plan.properties) {
    qos.properties().properties().emplace_back(name, value);
  }
}

}  // namespace irpos::dds::security
