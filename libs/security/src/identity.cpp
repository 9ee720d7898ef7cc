#include "uavrelay/security/identity.hpp"

#include <openssl/bio.h>
#include <openssl/err.h>
#include <openssl/evp.h>
#include <openssl/pem.h>
#include <openssl/pkcs7.h>
#include <openssl/x509.h>
#include <openssl/x509_vfy.h>

#include <ctime>
#include <fstream>
#include <memory>
#include <optional>
#include <regex>
#include <stdexcept>

namespace uavrelay::security {
namespace {
namespace fs = std::filesystem;

template <class T, void (*Free)(T*)>
struct Deleter {
  void operator()(T* p) const { Free(p); }
};
using Bio = std::unique_ptr<BIO, Deleter<BIO, BIO_free_all>>;
using X509Ptr = std::unique_ptr<X509, Deleter<X509, X509_free>>;
using Key = std::unique_ptr<EVP_PKEY, Deleter<EVP_PKEY, EVP_PKEY_free>>;
using Store = std::unique_ptr<X509_STORE, Deleter<X509_STORE, X509_STORE_free>>;
using StoreCtx = std::unique_ptr<X509_STORE_CTX, Deleter<X509_STORE_CTX, X509_STORE_CTX_free>>;
using Pkcs7 = std::unique_ptr<PKCS7, Deleter<PKCS7, PKCS7_free>>;

// The last OpenSSL error, or `fallback` when the queue is empty; clears the queue.
std::string openssl_error(const std::string& fallback) {
  const unsigned long e = ERR_peek_last_error();
  ERR_clear_error();
  if (e == 0) return fallback;
  const char* reason = ERR_reason_error_string(e);
  return reason != nullptr ? std::string(reason) : fallback;
}

Bio open_file(const fs::path& p) { return Bio(BIO_new_file(p.c_str(), "r")); }

X509Ptr read_certificate(const fs::path& p) {
  Bio in = open_file(p);
  if (!in) return nullptr;
  return X509Ptr(PEM_read_bio_X509(in.get(), nullptr, nullptr, nullptr));
}

std::string name_rfc2253(const X509_NAME* name) {
  Bio out(BIO_new(BIO_s_mem()));
  X509_NAME_print_ex(out.get(), name, 0, XN_FLAG_RFC2253);
  char* data = nullptr;
  const long n = BIO_get_mem_data(out.get(), &data);
  return std::string(data, static_cast<std::size_t>(n));
}

std::int64_t asn1_unix_s(const ASN1_TIME* t) {
  std::tm tm{};
  ASN1_TIME_to_tm(t, &tm);
  return static_cast<std::int64_t>(timegm(&tm));
}

std::string utc_text(std::int64_t unix_s) {
  const std::time_t t = static_cast<std::time_t>(unix_s);
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%d %H:%M:%S UTC", &tm);
  return buf;
}

// A store that trusts `ca` only and verifies at `now_unix_s`.
Store store_for(X509* ca, std::int64_t now_unix_s) {
  Store s(X509_STORE_new());
  X509_STORE_add_cert(s.get(), ca);
  X509_VERIFY_PARAM* param = X509_STORE_get0_param(s.get());
  X509_VERIFY_PARAM_set_time(param, static_cast<time_t>(now_unix_s));
  return s;
}

// The signed document's content when a signer the permissions CA vouches for signed it
// (as Fast DDS reads it: S/MIME, text), or the reason it did not.
struct Signed {
  std::optional<std::string> content;
  std::string why;
};
Signed verify_signed(const fs::path& p, X509* permissions_ca, std::int64_t now_unix_s) {
  Bio in = open_file(p);
  if (!in) return {std::nullopt, "cannot read it"};
  BIO* raw_data = nullptr;
  Pkcs7 p7(SMIME_read_PKCS7(in.get(), &raw_data));
  Bio data(raw_data);
  if (!p7) return {std::nullopt, "not an S/MIME signed document (" + openssl_error("unreadable") + ")"};
  Store store = store_for(permissions_ca, now_unix_s);
  Bio out(BIO_new(BIO_s_mem()));
  if (PKCS7_verify(p7.get(), nullptr, store.get(), data.get(), out.get(), PKCS7_TEXT) != 1) {
    return {std::nullopt, "not signed by the permissions CA (" + openssl_error("signature does not verify") + ")"};
  }
  char* text = nullptr;
  const long n = BIO_get_mem_data(out.get(), &text);
  return {std::string(text, static_cast<std::size_t>(n)), ""};
}

std::string without_spaces_after_commas(std::string s) {
  std::string out;
  for (std::size_t i = 0; i < s.size(); ++i) {
    out.push_back(s[i]);
    if (s[i] == ',') {
      while (i + 1 < s.size() && (s[i + 1] == ' ' || s[i + 1] == '\n' || s[i + 1] == '\t')) ++i;
    }
  }
  while (!out.empty() && (out.back() == ' ' || out.back() == '\n')) out.pop_back();
  while (!out.empty() && (out.front() == ' ' || out.front() == '\n')) out.erase(out.begin());
  return out;
}

// "2026-12-15T12:00:00" (the permissions' dateTime; a trailing Z or offset ignored: UTC).
std::optional<std::int64_t> xml_time(const std::string& s) {
  std::tm tm{};
  if (strptime(s.c_str(), "%Y-%m-%dT%H:%M:%S", &tm) == nullptr) return std::nullopt;
  return static_cast<std::int64_t>(timegm(&tm));
}

// Problems with the grant for `subject` in the permissions' content.
std::optional<std::string> grant_problem(const std::string& content, const std::string& subject, std::int64_t now_unix_s) {
  static const std::regex grant(R"(<grant\b[^>]*>([\s\S]*?)</grant>)");
  static const std::regex subj(R"(<subject_name>\s*([\s\S]*?)\s*</subject_name>)");
  static const std::regex before(R"(<not_before>\s*([^<\s]+)\s*</not_before>)");
  static const std::regex after(R"(<not_after>\s*([^<\s]+)\s*</not_after>)");
  std::vector<std::string> others;
  for (auto it = std::sregex_iterator(content.begin(), content.end(), grant); it != std::sregex_iterator(); ++it) {
    const std::string body = (*it)[1].str();
    std::smatch m;
    if (!std::regex_search(body, m, subj)) continue;
    const std::string s = without_spaces_after_commas(m[1].str());
    if (s != subject) {
      others.push_back(s);
      continue;
    }
    std::smatch b, a;
    if (!std::regex_search(body, b, before) || !std::regex_search(body, a, after)) {
      return "the grant for " + subject + " has no <validity> with <not_before> and <not_after>";
    }
    const auto nb = xml_time(b[1].str()), na = xml_time(a[1].str());
    if (!nb || !na) return "the grant for " + subject + " has an unreadable validity (" + b[1].str() + ", " + a[1].str() + ")";
    if (now_unix_s < *nb) return "the grant for " + subject + " is not valid before " + utc_text(*nb);
    if (now_unix_s > *na) return "the grant for " + subject + " expired on " + utc_text(*na);
    return std::nullopt;
  }
  std::string found;
  for (const auto& o : others) found += (found.empty() ? "" : "; ") + o;
  return "no grant for " + subject + (found.empty() ? std::string() : " (it has: " + found + ")");
}
}  // namespace

IdentityFiles fleet_files(const fs::path& dir, const std::string& identity) {
  IdentityFiles f;
  f.identity_ca = dir / "ca" / "identity_ca.pem";
  f.permissions_ca = dir / "ca" / "permissions_ca.pem";
  f.governance = dir / "governance.p7s";
  f.certificate = dir / identity / "cert.pem";
  f.private_key = dir / identity / "key.pem";
  f.permissions = dir / identity / "permissions.p7s";
  return f;
}

std::string certificate_subject(const fs::path& certificate) {
  X509Ptr c = read_certificate(certificate);
  if (!c) throw std::runtime_error(certificate.string() + ": not a PEM certificate");
  return name_rfc2253(X509_get_subject_name(c.get()));
}

std::int64_t certificate_not_after(const fs::path& certificate) {
  X509Ptr c = read_certificate(certificate);
  if (!c) throw std::runtime_error(certificate.string() + ": not a PEM certificate");
  return asn1_unix_s(X509_get0_notAfter(c.get()));
}

std::vector<Problem> check_identity(const IdentityFiles& files, std::int64_t now_unix_s) {
  std::vector<Problem> problems;
  for (const fs::path* p : {&files.identity_ca, &files.certificate, &files.private_key, &files.permissions_ca,
                            &files.governance, &files.permissions}) {
    std::error_code ec;
    if (!fs::is_regular_file(*p, ec)) problems.push_back({*p, "missing (or not a file)"});
    else if (!std::ifstream(*p)) problems.push_back({*p, "cannot be read"});
  }
  if (!problems.empty()) return problems;

  X509Ptr identity_ca = read_certificate(files.identity_ca);
  X509Ptr permissions_ca = read_certificate(files.permissions_ca);
  X509Ptr cert = read_certificate(files.certificate);
  if (!identity_ca) problems.push_back({files.identity_ca, "not a PEM certificate"});
  if (!permissions_ca) problems.push_back({files.permissions_ca, "not a PEM certificate"});
  if (!cert) problems.push_back({files.certificate, "not a PEM certificate"});
  Key key;
  {
    Bio in = open_file(files.private_key);
    key.reset(PEM_read_bio_PrivateKey(in.get(), nullptr, nullptr, nullptr));
    if (!key) problems.push_back({files.private_key, "not a PEM private key (or encrypted)"});
  }
  ERR_clear_error();
  if (cert && identity_ca) {
    const std::int64_t nb = asn1_unix_s(X509_get0_notBefore(cert.get()));
    const std::int64_t na = asn1_unix_s(X509_get0_notAfter(cert.get()));
    if (now_unix_s > na) {
      problems.push_back({files.certificate, "expired on " + utc_text(na)});
    } else if (now_unix_s < nb) {
      problems.push_back({files.certificate, "not valid before " + utc_text(nb)});
    } else {
      Store store = store_for(identity_ca.get(), now_unix_s);
      StoreCtx ctx(X509_STORE_CTX_new());
      X509_STORE_CTX_init(ctx.get(), store.get(), cert.get(), nullptr);
      if (X509_verify_cert(ctx.get()) != 1) {
        problems.push_back({files.certificate, "not signed by the identity CA " + files.identity_ca.string() + " (" +
                                                   X509_verify_cert_error_string(X509_STORE_CTX_get_error(ctx.get())) + ")"});
      }
    }
  }
  if (cert && key && X509_check_private_key(cert.get(), key.get()) != 1) {
    problems.push_back({files.private_key, "is not the key of " + files.certificate.string()});
  }
  ERR_clear_error();
  if (permissions_ca) {
    const Signed gov = verify_signed(files.governance, permissions_ca.get(), now_unix_s);
    if (!gov.content) problems.push_back({files.governance, gov.why});
    const Signed perm = verify_signed(files.permissions, permissions_ca.get(), now_unix_s);
    if (!perm.content) {
      problems.push_back({files.permissions, perm.why});
    } else if (cert) {
      if (auto why = grant_problem(*perm.content, name_rfc2253(X509_get_subject_name(cert.get())), now_unix_s)) {
        problems.push_back({files.permissions, *why});
      }
    }
  }
  return problems;
}

}  // namespace uavrelay::security
