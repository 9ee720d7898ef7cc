/* Test-only LD_PRELOAD shim for arm64 processes under qemu-user 7.2 (scripts/test-arm64).
 * qemu-user does not translate setsockopt(IPPROTO_IP, IP_MULTICAST_IF) and answers
 * ENOPROTOOPT; Fast DDS 2.9.1 sets that option on every outgoing UDP socket of a host
 * with more than one interface, even with unicast-only discovery, and without the socket
 * the emulated participant hears but is never heard. This makes that one failure a
 * success (the socket keeps the default outgoing interface, which is what unicast on
 * one host uses anyway). Never shipped: real arm64 hardware has no such problem. */
#define _GNU_SOURCE
#include <dlfcn.h>
#include <errno.h>
#include <netinet/in.h>
#include <sys/socket.h>

typedef int (*setsockopt_fn)(int, int, int, const void*, socklen_t);

int setsockopt(int fd, int level, int name, const void* value, socklen_t length) {
  static setsockopt_fn real = 0;
  if (real == 0) real = (setsockopt_fn)dlsym(RTLD_NEXT, "setsockopt");
  const int rc = real(fd, level, name, value, length);
  if (rc != 0 && errno == ENOPROTOOPT && level == IPPROTO_IP && name == IP_MULTICAST_IF) return 0;
  return rc;
}
