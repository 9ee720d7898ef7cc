// The identity checks against fleets made by the real script (configs/security/make-certs)
// and openssl: each way a fleet's files can be wrong, one at a time.
#include <catch2/catch.hpp>

#include <unistd.h>

#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <fstream>

#include "uavrelay/security/identity.hpp"

namespace fs = std::filesystem;
using Catch::Contains;
using namespace uavrelay::security;

namespace {
fs::path temp_root() {
  static const fs::path root = [] {
    auto d = fs::temp_directory_path() / ("uavrelay-security-" + std::to_string(getpid()));
    fs::remove_all(d);
    fs::create_directories(d);
    return d;
  }();
  return root;
}
void shell(const std::string& cmd) {
  INFO(cmd);
  REQUIRE(std::system(("(" + cmd + ") >> " + (temp_root() / "shell.log").string() + " 2>&1").c_str()) == 0);
}
// A fresh fleet (3 trackers) in its own directory.
fs::path fleet(const std::string& name, const std::string& args = "") {
  const auto d = temp_root() / name;
  shell(std::string(UAVRELAY_SOURCE_DIR) + "/configs/security/make-certs --out " + d.string() + " " + args);
  return d;
}
std::int64_t now_s() { return static_cast<std::int64_t>(std::time(nullptr)); }
// The one problem expected, on `file`.
void require_one(const std::vector<Problem>& problems, const fs::path& file, const std::string& what) {
  std::string all;
  for (const auto& p : problems) all += p.file.string() + ": " + p.what + "\n";
  INFO(all);
  REQUIRE(problems.size() == 1);
  REQUIRE(problems[0].file == file);
  REQUIRE_THAT(problems[0].what, Contains(what));
}
}  // namespace

TEST_CASE("a fleet made by make-certs passes for every identity, and its subjects are CN first", "[security]") {
  const auto f = fleet("good");
  for (const char* id : {"clock", "recorder", "relay", "viewer", "ctl", "tracker1", "tracker2", "tracker3"}) {
    INFO(id);
    REQUIRE(check_identity(fleet_files(f, id), now_s()).empty());
    REQUIRE(certificate_subject(fleet_files(f, id).certificate) == std::string("CN=") + id + ",O=uavrelay");
  }
  // Valid for --days (365 by default) from now, within a minute.
  const auto until = certificate_not_after(fleet_files(f, "relay").certificate);
  REQUIRE(std::llabs(until - (now_s() + 365 * 86400)) < 60);
}

TEST_CASE("expired and not yet valid identities and grants are refused with their dates", "[security]") {
  const auto f = fleet("dated");
  const auto files = fleet_files(f, "tracker1");
  // A year and a day on: the certificate and the grant have both expired.
  const auto later = check_identity(files, now_s() + 366 * 86400);
  REQUIRE(later.size() == 2);
  REQUIRE(later[0].file == files.certificate);
  REQUIRE_THAT(later[0].what, Contains("expired on"));
  REQUIRE(later[1].file == files.permissions);
  REQUIRE_THAT(later[1].what, Contains("the grant for CN=tracker1,O=uavrelay expired on"));
  // Two hours back (make-certs starts validity an hour back; the CAs start now, so
  // their signatures on governance and permissions do not verify then either).
  const auto earlier = check_identity(files, now_s() - 2 * 3600);
  REQUIRE(earlier.size() == 3);
  REQUIRE(earlier[0].file == files.certificate);
  REQUIRE_THAT(earlier[0].what, Contains("not valid before"));
  REQUIRE(earlier[1].file == files.governance);
  REQUIRE(earlier[2].file == files.permissions);
  // An identity issued with --start/--end in the past.
  shell(std::string(UAVRELAY_SOURCE_DIR) + "/configs/security/make-certs --out " + f.string() +
        " --only tracker2 --start 2020-01-01 --end 2020-02-01");
  const auto old = check_identity(fleet_files(f, "tracker2"), now_s());
  REQUIRE(old.size() == 2);
  REQUIRE_THAT(old[0].what, Contains("expired on 2020-02-01 00:00:00 UTC"));
}

TEST_CASE("a certificate, governance or permissions from another fleet's CAs is refused", "[security]") {
  const auto f = fleet("mine");
  const auto other = fleet("other");
  SECTION("identity signed by another identity CA") {
    auto files = fleet_files(f, "relay");
    files.certificate = fleet_files(other, "relay").certificate;
    files.private_key = fleet_files(other, "relay").private_key;
    // (its permissions name the same subject, so only the signature is wrong)
    require_one(check_identity(files, now_s()), files.certificate, "not signed by the identity CA");
  }
  SECTION("governance signed by another permissions CA") {
    auto files = fleet_files(f, "relay");
    files.governance = fleet_files(other, "relay").governance;
    require_one(check_identity(files, now_s()), files.governance, "not signed by the permissions CA");
  }
  SECTION("permissions signed by the participant itself") {
    auto files = fleet_files(f, "tracker2");
    const auto self = temp_root() / "self.p7s";
    shell("openssl smime -sign -text -in " + (f / "tracker2" / "permissions.xml").string() + " -out " + self.string() +
          " -signer " + files.certificate.string() + " -inkey " + files.private_key.string());
    files.permissions = self;
    require_one(check_identity(files, now_s()), self, "not signed by the permissions CA");
  }
  SECTION("permissions edited after signing") {
    auto files = fleet_files(f, "tracker2");
    const auto edited = temp_root() / "edited.p7s";
    shell("sed -e 's|rt/tracker2/telemetry|rt/tracker3/telemetry|' " + files.permissions.string() + " > " + edited.string());
    files.permissions = edited;
    require_one(check_identity(files, now_s()), edited, "not signed by the permissions CA");
  }
}

TEST_CASE("another identity's key or permissions, and missing files, are refused by name", "[security]") {
  const auto f = fleet("swapped");
  SECTION("the key of another identity") {
    auto files = fleet_files(f, "tracker2");
    files.private_key = fleet_files(f, "tracker1").private_key;
    require_one(check_identity(files, now_s()), files.private_key, "is not the key of");
  }
  SECTION("the permissions of another identity") {
    auto files = fleet_files(f, "tracker2");
    files.permissions = fleet_files(f, "tracker1").permissions;
    require_one(check_identity(files, now_s()), files.permissions,
                "no grant for CN=tracker2,O=uavrelay (it has: CN=tracker1,O=uavrelay)");
  }
  SECTION("an identity the fleet does not have") {
    const auto files = fleet_files(f, "tracker9");
    const auto problems = check_identity(files, now_s());
    REQUIRE(problems.size() == 3);  // certificate, key and permissions
    for (const auto& p : problems) REQUIRE_THAT(p.what, Contains("missing"));
  }
  SECTION("a file that is not a certificate") {
    auto files = fleet_files(f, "tracker2");
    files.certificate = files.permissions;  // S/MIME, not PEM
    const auto problems = check_identity(files, now_s());
    REQUIRE(!problems.empty());
    REQUIRE(problems[0].file == files.certificate);
    REQUIRE_THAT(problems[0].what, Contains("not a PEM certificate"));
    REQUIRE_THROWS(certificate_subject(files.certificate));
  }
}
