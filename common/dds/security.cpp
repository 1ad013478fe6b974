#include "security.hpp"

#include <ctime>
#include <fstream>
#include <iomanip>
#include <memory>
#include <mutex>
#include <sstream>
#include <vector>

#include <fastdds/dds/domain/qos/DomainParticipantQos.hpp>
#include <openssl/bio.h>
#include <openssl/err.h>
#include <openssl/pem.h>
#include <openssl/pkcs7.h>
#include <openssl/x509.h>
#include <openssl/x509_vfy.h>

namespace swarm::dds {
namespace fs = std::filesystem;

namespace {

template <class T, void (*F)(T*)> struct Free {
  void operator()(T* p) const { F(p); }
};
using X509Ptr = std::unique_ptr<X509, Free<X509, X509_free>>;
using KeyPtr = std::unique_ptr<EVP_PKEY, Free<EVP_PKEY, EVP_PKEY_free>>;
using StorePtr = std::unique_ptr<X509_STORE, Free<X509_STORE, X509_STORE_free>>;
using StoreCtxPtr = std::unique_ptr<X509_STORE_CTX, Free<X509_STORE_CTX, X509_STORE_CTX_free>>;
using Pkcs7Ptr = std::unique_ptr<PKCS7, Free<PKCS7, PKCS7_free>>;
void bio_free(BIO* b) { BIO_free(b); }
using BioPtr = std::unique_ptr<BIO, Free<BIO, bio_free>>;

[[noreturn]] void fail(const fs::path& file, const std::string& what) {
  throw CredentialError("DDS Security credential " + file.string() + ": " + what);
}

std::string openssl_reason() {
  const unsigned long e = ERR_get_error();
  ERR_clear_error();
  if (!e) return "no detail from OpenSSL";
  char buf[256];
  ERR_error_string_n(e, buf, sizeof buf);
  return buf;
}

std::string read_file(const fs::path& file) {
  std::error_code ec;
  if (!fs::is_regular_file(file, ec)) fail(file, "missing (not a regular file); issue it with `swarm keys`");
  std::ifstream in(file, std::ios::binary);
  if (!in) fail(file, "not readable by this process");
  std::ostringstream s;
  s << in.rdbuf();
  if (!in.good() && !in.eof()) fail(file, "read error");
  return s.str();
}

BioPtr mem_bio(const std::string& text) { return BioPtr(BIO_new_mem_buf(text.data(), static_cast<int>(text.size()))); }

std::string asn1_time(const ASN1_TIME* t) {
  BioPtr b(BIO_new(BIO_s_mem()));
  ASN1_TIME_print(b.get(), t);
  char* data = nullptr;
  const long n = BIO_get_mem_data(b.get(), &data);
  return std::string(data, static_cast<std::size_t>(n));
}

X509Ptr load_cert(const fs::path& file) {
  const std::string text = read_file(file);
  auto bio = mem_bio(text);
  X509Ptr c(PEM_read_bio_X509(bio.get(), nullptr, nullptr, nullptr));
  if (!c) fail(file, "not a PEM certificate (" + openssl_reason() + ")");
  if (X509_cmp_current_time(X509_get0_notBefore(c.get())) > 0)
    fail(file, "not valid before " + asn1_time(X509_get0_notBefore(c.get())) + " (check this host's clock)");
  if (X509_cmp_current_time(X509_get0_notAfter(c.get())) < 0)
    fail(file, "expired on " + asn1_time(X509_get0_notAfter(c.get())) + "; issue a new one (docs/DEPLOYMENT.md)");
  return c;
}

std::string subject_rfc2253(const X509* c) {
  BioPtr b(BIO_new(BIO_s_mem()));
  X509_NAME_print_ex(b.get(), X509_get_subject_name(c), 0, XN_FLAG_RFC2253 & ~ASN1_STRFLGS_ESC_MSB);
  char* data = nullptr;
  const long n = BIO_get_mem_data(b.get(), &data);
  return std::string(data, static_cast<std::size_t>(n));
}

StorePtr store_of(const X509* ca) {
  StorePtr s(X509_STORE_new());
  X509_STORE_add_cert(s.get(), const_cast<X509*>(ca));
  return s;
}

/// The S/MIME-signed text of `file`, verified against `ca` (what Fast DDS does with
/// governance and permissions files).
std::string verified_smime(const fs::path& file, const X509* ca, const fs::path& ca_file) {
  const std::string text = read_file(file);
  auto in = mem_bio(text);
  BIO* content_raw = nullptr;
  Pkcs7Ptr p7(SMIME_read_PKCS7(in.get(), &content_raw));
  BioPtr content(content_raw);
  if (!p7) fail(file, "not an S/MIME signed file (" + openssl_reason() + "); sign it with `openssl smime -sign`");
  auto store = store_of(ca);
  BioPtr out(BIO_new(BIO_s_mem()));
  if (PKCS7_verify(p7.get(), nullptr, store.get(), content.get(), out.get(), PKCS7_TEXT) != 1)
    fail(file, "its S/MIME signature does not verify against the permissions CA " + ca_file.string() + " (" +
                   openssl_reason() + ")");
  char* data = nullptr;
  const long n = BIO_get_mem_data(out.get(), &data);
  return std::string(data, static_cast<std::size_t>(n));
}

/// The contents of every <tag ...>...</tag> in `xml` (no nesting of the same tag).
std::vector<std::string> elements(const std::string& xml, const std::string& tag) {
  std::vector<std::string> out;
  const std::string open = "<" + tag, close = "</" + tag + ">";
  for (std::size_t p = xml.find(open); p != std::string::npos; p = xml.find(open, p + 1)) {
    const std::size_t after = p + open.size();
    if (after >= xml.size() || (xml[after] != '>' && xml[after] != ' ' && xml[after] != '\t' && xml[after] != '\n'))
      continue;  // a longer tag name
    const std::size_t b = xml.find('>', after), e = xml.find(close, after);
    if (b == std::string::npos || e == std::string::npos) break;
    out.push_back(xml.substr(b + 1, e - b - 1));
    p = e;
  }
  return out;
}

std::string trim(std::string s) {
  const auto b = s.find_first_not_of(" \t\r\n"), e = s.find_last_not_of(" \t\r\n");
  return b == std::string::npos ? std::string{} : s.substr(b, e - b + 1);
}

/// "CN=a, O=b" and "CN=a,O=b" are one name (RFC 2253 allows spaces after separators).
std::string normal_dn(const std::string& s) {
  std::string out;
  for (std::size_t i = 0; i < s.size(); ++i) {
    const char c = s[i];
    if (c == ' ' && (out.empty() || out.back() == ',' || out.back() == '=')) continue;
    if ((c == ',' || c == '=') && !out.empty() && out.back() == ' ') out.pop_back();
    out.push_back(c);
  }
  return trim(out);
}

/// An XML dateTime "YYYY-MM-DDTHH:MM:SS" (UTC, as keys.sh writes it) in seconds since 1970.
std::optional<std::time_t> xml_time(const std::string& s) {
  std::tm tm{};
  std::istringstream in(trim(s));
  in >> std::get_time(&tm, "%Y-%m-%dT%H:%M:%S");
  if (in.fail()) return std::nullopt;
  return timegm(&tm);
}

void check_grant(const fs::path& file, const std::string& xml, const std::string& subject) {
  std::vector<std::string> subjects;
  for (const auto& grant : elements(xml, "grant")) {
    const auto names = elements(grant, "subject_name");
    if (names.empty()) continue;
    subjects.push_back(trim(names.front()));
    if (normal_dn(names.front()) != normal_dn(subject)) continue;
    const auto nb = elements(grant, "not_before"), na = elements(grant, "not_after");
    const std::time_t now = std::time(nullptr);
    if (!nb.empty()) {
      const auto t = xml_time(nb.front());
      if (!t) fail(file, "grant for '" + subject + "': <not_before> '" + nb.front() + "' is not YYYY-MM-DDTHH:MM:SS");
      if (now < *t) fail(file, "grant for '" + subject + "' not valid before " + trim(nb.front()) + " UTC");
    }
    if (!na.empty()) {
      const auto t = xml_time(na.front());
      if (!t) fail(file, "grant for '" + subject + "': <not_after> '" + na.front() + "' is not YYYY-MM-DDTHH:MM:SS");
      if (now > *t) fail(file, "grant for '" + subject + "' expired on " + trim(na.front()) + " UTC; issue new permissions");
    }
    return;
  }
  std::string found;
  for (const auto& s : subjects) found += (found.empty() ? "'" : ", '") + s + "'";
  fail(file, "no grant whose <subject_name> equals the certificate's subject '" + subject + "' (found " +
                 (found.empty() ? std::string("none") : found) + "); the names must match exactly");
}

std::mutex g_m;
std::optional<Credentials> g_creds;

}  // namespace

Credentials load_credentials(const fs::path& dir, const std::string& name) {
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) fail(dir, "not a folder (create one with `swarm keys DIR --agents N`)");
  if (!fs::is_directory(dir / name, ec))
    fail(dir / name, "no credentials for process '" + name + "' in this folder (issue them with `swarm keys`)");
  Credentials c{dir / "identity_ca.pem", dir / "permissions_ca.pem", dir / "governance.p7s",
                dir / name / "cert.pem",  dir / name / "key.pem",     dir / name / "permissions.p7s"};
  const X509Ptr identity_ca = load_cert(c.identity_ca);
  const X509Ptr permissions_ca = load_cert(c.permissions_ca);
  const X509Ptr cert = load_cert(c.certificate);
  {
    auto store = store_of(identity_ca.get());
    StoreCtxPtr ctx(X509_STORE_CTX_new());
    X509_STORE_CTX_init(ctx.get(), store.get(), cert.get(), nullptr);
    if (X509_verify_cert(ctx.get()) != 1)
      fail(c.certificate, std::string("not signed by the identity CA ") + c.identity_ca.string() + " (" +
                              X509_verify_cert_error_string(X509_STORE_CTX_get_error(ctx.get())) + ")");
  }
  {
    const std::string text = read_file(c.private_key);
    auto bio = mem_bio(text);
    KeyPtr key(PEM_read_bio_PrivateKey(bio.get(), nullptr, nullptr, nullptr));
    if (!key) fail(c.private_key, "not a PEM private key (" + openssl_reason() + ")");
    if (X509_check_private_key(cert.get(), key.get()) != 1)
      fail(c.private_key, "not the key of the certificate " + c.certificate.string());
  }
  verified_smime(c.governance, permissions_ca.get(), c.permissions_ca);
  const std::string perms = verified_smime(c.permissions, permissions_ca.get(), c.permissions_ca);
  check_grant(c.permissions, perms, subject_rfc2253(cert.get()));
  return c;
}

void set_security_properties(eprosima::fastdds::dds::DomainParticipantQos& pqos, const Credentials& c) {
  auto& props = pqos.properties().properties();
  const auto uri = [](const fs::path& p) { return "file://" + fs::absolute(p).lexically_normal().string(); };
  const std::pair<std::string, std::string> all[] = {
      {"dds.sec.auth.plugin", "builtin.PKI-DH"},
      {"dds.sec.auth.builtin.PKI-DH.identity_ca", uri(c.identity_ca)},
      {"dds.sec.auth.builtin.PKI-DH.identity_certificate", uri(c.certificate)},
      {"dds.sec.auth.builtin.PKI-DH.private_key", uri(c.private_key)},
      {"dds.sec.access.plugin", "builtin.Access-Permissions"},
      {"dds.sec.access.builtin.Access-Permissions.permissions_ca", uri(c.permissions_ca)},
      {"dds.sec.access.builtin.Access-Permissions.governance", uri(c.governance)},
      {"dds.sec.access.builtin.Access-Permissions.permissions", uri(c.permissions)},
      {"dds.sec.crypto.plugin", "builtin.AES-GCM-GMAC"},
  };
  for (const auto& [k, v] : all) props.emplace_back(k, v);
}

void use_credentials(std::optional<Credentials> c) {
  std::lock_guard<std::mutex> l(g_m);
  g_creds = std::move(c);
}

std::optional<Credentials> process_credentials() {
  std::lock_guard<std::mutex> l(g_m);
  return g_creds;
}

}  // namespace swarm::dds
