#pragma once
// DDS Security identities of a fleet (docs/security.md), checked before a participant
// is created: Fast DDS's builtin plugins refuse the same files later, with a log line
// that names neither the file nor the reason. Pure: OpenSSL and the files, no DDS, and
// the time to check validity at is passed in.
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace uavrelay::security {

/// The six files Fast DDS's PKI-DH, Access-Permissions and AES-GCM-GMAC plugins need.
struct IdentityFiles {
  std::filesystem::path identity_ca;     ///< CA that signed every participant's certificate
  std::filesystem::path certificate;     ///< this participant's identity (X.509, PEM)
  std::filesystem::path private_key;     ///< its key (PEM)
  std::filesystem::path permissions_ca;  ///< CA that signed governance and permissions
  std::filesystem::path governance;      ///< the domain's rules (S/MIME signed XML)
  std::filesystem::path permissions;     ///< what this identity may publish and read (S/MIME signed XML)
};

/// The layout configs/security/make-certs writes: `dir`/ca/{identity_ca,permissions_ca}.pem,
/// `dir`/governance.p7s and `dir`/`identity`/{cert.pem,key.pem,permissions.p7s}.
[[nodiscard]] IdentityFiles fleet_files(const std::filesystem::path& dir, const std::string& identity);

/// One reason the middleware would refuse these files.
struct Problem {
  std::filesystem::path file;
  std::string what;
};

/// Everything wrong with `files` at `now_unix_s` (seconds since 1970, UTC); empty when
/// Fast DDS will accept them: every file readable; the certificate signed by the
/// identity CA and valid now; the key the certificate's; governance and permissions
/// signed by the permissions CA; a grant in the permissions for the certificate's
/// subject, valid now.
[[nodiscard]] std::vector<Problem> check_identity(const IdentityFiles& files, std::int64_t now_unix_s);

/// The certificate's subject in RFC 2253 order ("CN=tracker1,O=uavrelay"), the form
/// the permissions' <subject_name> is compared in; throws std::runtime_error when the
/// file is not a PEM certificate.
[[nodiscard]] std::string certificate_subject(const std::filesystem::path& certificate);

/// The certificate's validity end, seconds since 1970 UTC (throws as above).
[[nodiscard]] std::int64_t certificate_not_after(const std::filesystem::path& certificate);

}  // namespace uavrelay::security
