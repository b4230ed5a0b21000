// The enclave checks and the ROS_SECURITY_* handling, on a keystore made by scripts/irpos-keystore
// (IRPOS_KEYSTORE_TOOL) and on certificates made here with OpenSSL (expired, not yet valid,
// foreign CA), so every named error is seen once.
#include "irpos/dds/security.hpp"

#include <gtest/gtest.h>
#include <openssl/evp.h>
#include <openssl/pem.h>
#include <openssl/x509.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <map>
#include <memory>
#include <string>

namespace irpos::dds::security {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::system_clock;

// Runs the keystore tool; its exit status.
int keystoreTool(const std::string& args) {
  const std::string cmd = std::string(IRPOS_KEYSTORE_TOOL) + " " + args + " >/dev/null";
  return std::system(cmd.c_str());
}

Environment fakeEnvironment(std::map<std::string, std::string> vars) {
  return [vars = std::move(vars)](const char* name) -> std::optional<std::string> {
    const auto it = vars.find(name);
    if (it == vars.end()) return std::nullopt;
    return it->second;
  };
}

struct KeyFree {
  void operator()(EVP_PKEY* k) const { EVP_PKEY_free(k); }
};
struct X509Free {
  void operator()(X509* x) const { X509_free(x); }
};
using Key = std::unique_ptr<EVP_PKEY, KeyFree>;
using Cert = std::unique_ptr<X509, X509Free>;

Key newKey() {
  return Key(EVP_EC_gen("P-256"));
}

Key readKey(const fs::path& p) {
  FILE* f = std::fopen(p.c_str(), "r");
  Key k(f ? PEM_read_PrivateKey(f, nullptr, nullptr, nullptr) : nullptr);
  if (f) std::fclose(f);
  return k;
}

Cert readCert(const fs::path& p) {
  FILE* f = std::fopen(p.c_str(), "r");
  Cert c(f ? PEM_read_X509(f, nullptr, nullptr, nullptr) : nullptr);
  if (f) std::fclose(f);
  return c;
}

// A certificate CN=cn for `key`, valid from now + from_s to now + to_s, signed by issuer_key
// (its issuer name that of `issuer`, or its own when null: self-signed).
Cert makeCert(const std::string& cn, EVP_PKEY* key, X509* issuer, EVP_PKEY* issuer_key, long from_s,
              long to_s) {
  Cert c(X509_new());
  X509_set_version(c.get(), 2);
  ASN1_INTEGER_set(X509_get_serialNumber(c.get()), 42);
  X509_gmtime_adj(X509_getm_notBefore(c.get()), from_s);
  X509_gmtime_adj(X509_getm_notAfter(c.get()), to_s);
  X509_set_pubkey(c.get(), key);
  X509_NAME* name = X509_get_subject_name(c.get());
  X509_NAME_add_entry_by_txt(name, "CN", MBSTRING_ASC,
                             reinterpret_cast<const unsigned char*>(cn.c_str()), -1, -1, 0);
  X509_set_issuer_name(c.get(), issuer ? X509_get_subject_name(issuer) : name);
  X509_sign(c.get(), issuer_key, EVP_sha256());
  return c;
}

void writeCert(X509* c, const fs::path& p) {
  fs::remove(p);
  FILE* f = std::fopen(p.c_str(), "w");
  ASSERT_NE(f, nullptr);
  PEM_write_X509(f, c);
  std::fclose(f);
}

void writeKey(EVP_PKEY* k, const fs::path& p) {
  fs::remove(p);
  FILE* f = std::fopen(p.c_str(), "w");
  ASSERT_NE(f, nullptr);
  PEM_write_PrivateKey(f, k, nullptr, nullptr, 0, nullptr, nullptr);
  std::fclose(f);
}

constexpr long kDay = 86400;

// One keystore for the suite (key generation and signing take a moment); every test works on a
// copy of one enclave (symlinks followed) in its own folder.
class Security : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    root_ = fs::temp_directory_path() / ("irpos_security_test_" + std::to_string(getpid()));
    fs::remove_all(root_);
    ks_ = root_ / "ks";
    ASSERT_EQ(keystoreTool("create-keystore " + ks_.string() + " --domain 7"), 0);
    ASSERT_EQ(keystoreTool("create-enclave " + ks_.string() +
                           " /irpos/v1/service --role service --vehicle v1"),
              0);
    ASSERT_EQ(keystoreTool("create-enclave " + ks_.string() + " /irpos/dashboard --role reader"),
              0);
  }
  static void TearDownTestSuite() { fs::remove_all(root_); }

  void SetUp() override {
    copy_ = root_ / ::testing::UnitTest::GetInstance()->current_test_info()->name();
    fs::remove_all(copy_);
    fs::create_directories(copy_ / "enclaves" / "e");
    fs::copy(ks_ / "enclaves/irpos/v1/service", copy_ / "enclaves" / "e",
             fs::copy_options::recursive);
    files_ = enclaveFiles(copy_, "/e");
  }

  std::string validate() { return validateEnclave(files_, Clock::now()); }

  // The keystore's CA certificate and key (they sign identities, governance and permissions).
  static Cert caCert() { return readCert(ks_ / "public/ca.cert.pem"); }
  static Key caKey() { return readKey(ks_ / "private/ca.key.pem"); }

  static fs::path root_;  // this test process's scratch folder
  static fs::path ks_;    // the keystore made by irpos-keystore
  fs::path copy_;         // this test's keystore copy holding enclave "/e"
  EnclaveFiles files_;    // the files of copy_'s "/e"
};
fs::path Security::root_;
fs::path Security::ks_;

TEST_F(Security, KeystoreToolEnclavesAreValid) {
  EXPECT_EQ(validate(), "");
  EXPECT_EQ(validateEnclave(enclaveFiles(ks_, "/irpos/dashboard"), Clock::now()), "");
  EXPECT_EQ(validateEnclave(enclaveFiles(ks_, "/irpos/v1/service"), Clock::now()), "");
}

TEST_F(Security, KeystoreToolIsIdempotent) {
  const auto cert_before = fs::last_write_time(ks_ / "enclaves/irpos/dashboard/cert.pem");
  const auto p7s_before = fs::last_write_time(ks_ / "enclaves/irpos/dashboard/permissions.p7s");
  ASSERT_EQ(keystoreTool("create-keystore " + ks_.string() + " --domain 7"), 0);
  ASSERT_EQ(keystoreTool("create-enclave " + ks_.string() + " /irpos/dashboard --role reader"), 0);
  EXPECT_EQ(fs::last_write_time(ks_ / "enclaves/irpos/dashboard/cert.pem"), cert_before);
  EXPECT_EQ(fs::last_write_time(ks_ / "enclaves/irpos/dashboard/permissions.p7s"), p7s_before);
}

TEST_F(Security, KeystoreToolRefusesBadUsage) {
  EXPECT_EQ(keystoreTool("create-enclave " + ks_.string() + " relative/name --role reader 2>&1"),
            2 << 8);
  EXPECT_EQ(keystoreTool("create-enclave " + ks_.string() + " /irpos/x --role writer 2>&1"),
            2 << 8);
  EXPECT_FALSE(fs::exists(ks_ / "enclaves/irpos/x"));  // nothing made for a refused command
  EXPECT_EQ(
      keystoreTool("create-enclave " + (root_ / "none").string() + " /irpos/x --role reader 2>&1"),
      2 << 8);
  EXPECT_EQ(keystoreTool("create-keystore " + (root_ / "ks2").string() + " --domain 233 2>&1"),
            2 << 8);
}

TEST_F(Security, PropertiesAreTheBuiltinPluginsOnFileUris) {
  const auto props = participantProperties(files_);
  const std::map<std::string, std::string> m(props.begin(), props.end());
  ASSERT_EQ(m.size(), 9u);
  EXPECT_EQ(m.at("dds.sec.auth.plugin"), "builtin.PKI-DH");
  EXPECT_EQ(m.at("dds.sec.access.plugin"), "builtin.Access-Permissions");
  EXPECT_EQ(m.at("dds.sec.crypto.plugin"), "builtin.AES-GCM-GMAC");
  EXPECT_EQ(m.at("dds.sec.auth.builtin.PKI-DH.identity_ca"),
            "file://" + (copy_ / "enclaves/e/identity_ca.cert.pem").string());
  EXPECT_EQ(m.at("dds.sec.auth.builtin.PKI-DH.identity_certificate"),
            "file://" + (copy_ / "enclaves/e/cert.pem").string());
  EXPECT_EQ(m.at("dds.sec.auth.builtin.PKI-DH.private_key"),
            "file://" + (copy_ / "enclaves/e/key.pem").string());
  EXPECT_EQ(m.at("dds.sec.access.builtin.Access-Permissions.permissions_ca"),
            "file://" + (copy_ / "enclaves/e/permissions_ca.cert.pem").string());
  EXPECT_EQ(m.at("dds.sec.access.builtin.Access-Permissions.governance"),
            "file://" + (copy_ / "enclaves/e/governance.p7s").string());
  EXPECT_EQ(m.at("dds.sec.access.builtin.Access-Permissions.permissions"),
            "file://" + (copy_ / "enclaves/e/permissions.p7s").string());
}

TEST_F(Security, EnclaveNamesFollowRcl) {
  EXPECT_EQ(enclaveFiles("/ks", "/").dir, fs::path("/ks/enclaves"));
  EXPECT_EQ(enclaveFiles("/ks", "/irpos/v1/service").certificate,
            fs::path("/ks/enclaves/irpos/v1/service/cert.pem"));
}

TEST_F(Security, MissingFileIsNamed) {
  fs::remove(files_.permissions);
  EXPECT_EQ(validate(), "missing file " + files_.permissions.string());
}

TEST_F(Security, UnreadableKeyIsNamed) {
  std::ofstream(files_.private_key) << "not a key\n";
  EXPECT_EQ(validate(), "cannot read private key " + files_.private_key.string() +
                            " (not an unencrypted PEM private key)");
}

TEST_F(Security, KeyOfAnotherIdentityIsNamed) {
  writeKey(newKey().get(), files_.private_key);
  EXPECT_EQ(validate(), "private key " + files_.private_key.string() +
                            " does not belong to certificate " + files_.certificate.string());
}

TEST_F(Security, ExpiredCertificateIsNamed) {
  const Key key = readKey(files_.private_key);
  const Cert ca = caCert();
  const Key ca_key = caKey();
  writeCert(makeCert("/e", key.get(), ca.get(), ca_key.get(), -30 * kDay, -kDay).get(),
            files_.certificate);
  const std::string error = validate();
  EXPECT_EQ(error.rfind("certificate " + files_.certificate.string() + " expired on 20", 0), 0u)
      << error;
  EXPECT_NE(error.find(" UTC"), std::string::npos) << error;
}

TEST_F(Security, NotYetValidCertificateIsNamed) {
  const Key key = readKey(files_.private_key);
  const Cert ca = caCert();
  const Key ca_key = caKey();
  writeCert(makeCert("/e", key.get(), ca.get(), ca_key.get(), kDay, 30 * kDay).get(),
            files_.certificate);
  const std::string error = validate();
  EXPECT_EQ(
      error.rfind("certificate " + files_.certificate.string() + " is not valid before 20", 0), 0u)
      << error;
}

TEST_F(Security, CertificateOfAnotherCaIsNamed) {
  const Key key = readKey(files_.private_key);
  const Key other_ca_key = newKey();
  const Cert other_ca = makeCert("irpos CA", other_ca_key.get(), nullptr, other_ca_key.get(), 0,
                                 kDay);  // same name, other key: a forgery
  writeCert(makeCert("/e", key.get(), other_ca.get(), other_ca_key.get(), 0, kDay).get(),
            files_.certificate);
  EXPECT_EQ(validate(), "certificate " + files_.certificate.string() +
                            " is not signed by the identity CA " + files_.identity_ca.string());
}

TEST_F(Security, ExpiredCaIsNamed) {
  const Key ca_key = caKey();
  writeCert(makeCert("irpos CA", ca_key.get(), nullptr, ca_key.get(), -30 * kDay, -kDay).get(),
            files_.identity_ca);
  const std::string error = validate();
  EXPECT_EQ(error.rfind("certificate " + files_.identity_ca.string() + " expired on", 0), 0u)
      << error;
}

TEST_F(Security, ChangedPermissionsAreNamed) {
  // Widen the grant after signing: the signature no longer matches.
  std::ifstream in(files_.permissions);
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  in.close();
  const auto at = text.find("rt/v1/irpos/can_status");
  ASSERT_NE(at, std::string::npos);
  text.replace(at, 22, "rt/v1/irpos/*         ");
  std::ofstream(files_.permissions) << text;
  const std::string error = validate();
  EXPECT_EQ(error, "permissions " + files_.permissions.string() +
                       " is not signed by the permissions CA " + files_.permissions_ca.string() +
                       " (or was changed after signing)");
}

TEST_F(Security, GovernanceOfAnotherKeystoreIsNamed) {
  const fs::path other = root_ / "other_ks";
  ASSERT_EQ(keystoreTool("create-keystore " + other.string()), 0);
  fs::remove(files_.governance);
  fs::copy_file(other / "enclaves/governance.p7s", files_.governance);
  EXPECT_EQ(validate(), "governance " + files_.governance.string() +
                            " is not signed by the permissions CA " +
                            files_.permissions_ca.string() + " (or was changed after signing)");
}

TEST_F(Security, GarbageGovernanceIsNamed) {
  fs::remove(files_.governance);
  std::ofstream(files_.governance) << "<dds/>\n";
  EXPECT_EQ(validate(),
            "governance " + files_.governance.string() + " is not an S/MIME signed file");
}

// --- planSecurity: config, environment, strategy ---

TEST_F(Security, OffUnlessEnabled) {
  const auto r = planSecurity({}, fakeEnvironment({{"ROS_SECURITY_KEYSTORE", ks_.string()}}), "/e");
  ASSERT_TRUE(r.plan) << r.error;
  EXPECT_TRUE(r.plan->properties.empty());
  EXPECT_EQ(r.plan->notice, "");
}

TEST_F(Security, EnvironmentAsRos2) {
  const auto r = planSecurity({},
                              fakeEnvironment({{"ROS_SECURITY_ENABLE", "true"},
                                               {"ROS_SECURITY_STRATEGY", "Enforce"},
                                               {"ROS_SECURITY_KEYSTORE", copy_.string()},
                                               {"ROS_SECURITY_ENCLAVE_OVERRIDE", "/e"}}),
                              "/irpos/default");
  ASSERT_TRUE(r.plan) << r.error;
  EXPECT_EQ(r.plan->enclave, "/e");
  EXPECT_EQ(r.plan->properties.size(), 9u);
}

TEST_F(Security, EnclaveAliasAndDefault) {
  const auto alias = planSecurity({},
                                  fakeEnvironment({{"ROS_SECURITY_ENABLE", "true"},
                                                   {"ROS_SECURITY_KEYSTORE", copy_.string()},
                                                   {"ROS_SECURITY_ENCLAVE", "/e"}}),
                                  "/irpos/default");
  ASSERT_TRUE(alias.plan) << alias.error;
  EXPECT_EQ(alias.plan->enclave, "/e");
  const auto fallback = planSecurity(
      {},
      fakeEnvironment({{"ROS_SECURITY_ENABLE", "true"}, {"ROS_SECURITY_KEYSTORE", copy_.string()}}),
      "/e");
  ASSERT_TRUE(fallback.plan) << fallback.error;
  EXPECT_EQ(fallback.plan->enclave, "/e");
}

TEST_F(Security, ConfigWinsOverEnvironment) {
  Settings config;
  config.enable = true;
  config.keystore = copy_.string();
  config.enclave = "/e";
  config.strategy = Strategy::Enforce;
  const auto r = planSecurity(config,
                              fakeEnvironment({{"ROS_SECURITY_ENABLE", "false"},
                                               {"ROS_SECURITY_KEYSTORE", "/nonexistent"},
                                               {"ROS_SECURITY_ENCLAVE_OVERRIDE", "/nope"}}),
                              "/irpos/default");
  ASSERT_TRUE(r.plan) << r.error;
  EXPECT_EQ(r.plan->enclave, "/e");
  EXPECT_EQ(r.plan->properties.size(), 9u);
}

TEST_F(Security, BadEnvironmentValuesAreErrors) {
  auto r = planSecurity({}, fakeEnvironment({{"ROS_SECURITY_ENABLE", "1"}}), "/e");
  EXPECT_FALSE(r.plan);
  EXPECT_EQ(r.error, "ROS_SECURITY_ENABLE: '1' is neither 'true' nor 'false'");
  r = planSecurity({}, fakeEnvironment({{"ROS_SECURITY_STRATEGY", "enforce"}}), "/e");
  EXPECT_FALSE(r.plan);
  EXPECT_EQ(r.error, "ROS_SECURITY_STRATEGY: 'enforce' is neither 'Enforce' nor 'Permissive'");
  r = planSecurity({},
                   fakeEnvironment({{"ROS_SECURITY_ENABLE", "true"},
                                    {"ROS_SECURITY_KEYSTORE", copy_.string()},
                                    {"ROS_SECURITY_ENCLAVE_OVERRIDE", "e/"}}),
                   "/e");
  EXPECT_FALSE(r.plan);
  EXPECT_EQ(r.error,
            "ROS_SECURITY_ENCLAVE_OVERRIDE: 'e/' is not an absolute ROS name (e.g. "
            "/irpos/v1/service)");
}

TEST_F(Security, EnforceRefusesMissingEnclave) {
  Settings config;
  config.enable = true;
  config.keystore = copy_.string();
  config.enclave = "/irpos/v9/service";
  config.strategy = Strategy::Enforce;
  const auto r = planSecurity(config, fakeEnvironment({}), "/e");
  EXPECT_FALSE(r.plan);
  EXPECT_EQ(r.error, "enclave /irpos/v9/service (dds.security.enclave): folder " +
                         (copy_ / "enclaves/irpos/v9/service").string() +
                         " not found (dds.security.strategy: Enforce)");
}

TEST_F(Security, PermissiveRunsUnsecuredOnMissingFile) {
  fs::remove(files_.private_key);
  const auto env = fakeEnvironment({{"ROS_SECURITY_ENABLE", "true"},
                                    {"ROS_SECURITY_KEYSTORE", copy_.string()},
                                    {"ROS_SECURITY_ENCLAVE_OVERRIDE", "/e"}});
  const auto permissive = planSecurity({}, env, "/e");
  ASSERT_TRUE(permissive.plan) << permissive.error;
  EXPECT_TRUE(permissive.plan->properties.empty());
  EXPECT_EQ(permissive.plan->notice, "enclave /e: missing file " + files_.private_key.string() +
                                         ": running WITHOUT DDS Security (Permissive)");
  Settings enforce;
  enforce.strategy = Strategy::Enforce;
  const auto enforced = planSecurity(enforce, env, "/e");
  EXPECT_FALSE(enforced.plan);
  EXPECT_EQ(enforced.error, "enclave /e: missing file " + files_.private_key.string() +
                                " (dds.security.strategy: Enforce)");
}

TEST_F(Security, BadFilesAreErrorsEvenWhenPermissive) {
  std::ofstream(files_.private_key) << "garbage\n";
  const auto r = planSecurity(
      {},
      fakeEnvironment({{"ROS_SECURITY_ENABLE", "true"}, {"ROS_SECURITY_KEYSTORE", copy_.string()}}),
      "/e");
  EXPECT_FALSE(r.plan);
  EXPECT_EQ(r.error, "enclave /e: cannot read private key " + files_.private_key.string() +
                         " (not an unencrypted PEM private key)");
}

TEST_F(Security, EnforceWithoutKeystore) {
  const auto r = planSecurity(
      {}, fakeEnvironment({{"ROS_SECURITY_ENABLE", "true"}, {"ROS_SECURITY_STRATEGY", "Enforce"}}),
      "/e");
  EXPECT_FALSE(r.plan);
  EXPECT_EQ(r.error,
            "security enabled (ROS_SECURITY_ENABLE) but no keystore: set dds.security.keystore or "
            "ROS_SECURITY_KEYSTORE (ROS_SECURITY_STRATEGY: Enforce)");
}

}  // namespace
}  // namespace irpos::dds::security
