// `aspace keygen NAME`: a CURVE key pair for deploying across hosts (docs/deploy.md). Writes
// NAME.key (public and secret key, mode 0600; an existing file is never overwritten) and NAME.pub
// (the public key, for peers and allow-lists).
#include <iostream>
#include <memory>

#include "Command.h"
#include "aspace/stream/CurveKeys.h"

namespace aspace::cli {
namespace {

std::function<int()> configureKeygen(CLI::App& sub) {
  auto name = std::make_shared<std::string>();
  sub.add_option("NAME", *name, "Writes NAME.key (secret, mode 0600) and NAME.pub (public)")->required();
  return [name] {
    const stream::CurveKeyPair pair = stream::CurveKeys::generate();
    stream::CurveKeys::write(*name, pair);
    std::cout << pair.public_key << "\n";
    std::cerr << "keygen: wrote " << *name << ".key (secret, mode 0600) and " << *name << ".pub\n";
    return 0;
  };
}

}  // namespace

ASPACE_REGISTER_COMMAND(keygen, "keygen", "Make a CURVE key pair (NAME.key, NAME.pub) for endpoints off loopback",
                        configureKeygen);

}  // namespace aspace::cli
