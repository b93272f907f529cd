#pragma once

// DDS Security documents derived from the topic table (topics.hpp), so that
// who may publish what has one source: a process may publish the topics it
// is the writer of (and those any process writes); every authenticated
// process may subscribe. Command and state topics are encrypted
// (AES-GCM-GMAC); the rest are access-controlled in the clear. deploy/security/make_pki.sh signs the
// documents with the CA's key.
#include <string>
#include <vector>

namespace vil::dds {

// Every process that holds an identity: the stack's, the recorder, the
// DSRC adapter and the operator's front door.
std::vector<std::string> security_identities();

// The X.509 subject of a process's certificate, in RFC 2253 order (most
// specific first), as the permissions document must spell it.
std::string security_subject(const std::string& process);

std::string governance_xml();
std::string permissions_xml();

}  // namespace vil::dds
