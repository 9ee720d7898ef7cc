find_package(OpenSSL 3 REQUIRED)
# INTERNAL: used by the services only (no OpenSSL in the installed libraries' interface).
uavrelay_library(security INTERNAL
  SOURCES src/identity.cpp
  PRIVATE_DEPS OpenSSL::Crypto)
