#!/usr/bin/env bash
# DDS Security material for `--secure DIR`: a CA, one identity (ECDSA P-256
# key and certificate signed by the CA) per process, and the governance and
# permissions documents (written by `vil security-policy` from the topic
# table) signed by the CA as S/MIME.
#
# Usage: make_pki.sh DIR [VIL_BINARY]
# Keys stay in DIR (mode 600). On vehicle computers, give each computer only
# its own key: ca.crt, governance.smime, permissions.smime and <process>.crt/.key.
set -euo pipefail
dir="${1:?usage: make_pki.sh DIR [path to vil]}"
vil="${2:-$(cd "$(dirname "$0")/../.." && pwd)/build/bin/vil}"
[[ -x "$vil" ]] || { echo "make_pki: no $vil: build first or pass the path to vil" >&2; exit 2; }
command -v openssl >/dev/null || { echo "make_pki: openssl is missing" >&2; exit 2; }
mkdir -p "$dir"
umask 077
cd "$dir"

openssl ecparam -name prime256v1 -genkey -noout -out ca.key 2>/dev/null
openssl req -x509 -new -key ca.key -sha256 -days 3650 -subj "/C=US/O=VIL runtime/CN=VIL runtime CA" -out ca.crt

"$vil" security-policy --out .
while read -r process subject; do
  # subjects.txt holds RFC 2253 order (CN first); openssl -subj wants it the other way round.
  openssl_subject="/$(tr ',' '\n' <<<"$subject" | tac | paste -sd/)"
  openssl ecparam -name prime256v1 -genkey -noout -out "$process.key" 2>/dev/null
  openssl req -new -key "$process.key" -subj "$openssl_subject" -out "$process.csr"
  openssl x509 -req -in "$process.csr" -CA ca.crt -CAkey ca.key -CAcreateserial -days 3650 -sha256 \
    -out "$process.crt" 2>/dev/null
  rm -f "$process.csr"
done <subjects.txt
for doc in governance permissions; do
  openssl smime -sign -in "$doc.xml" -text -out "$doc.smime" -signer ca.crt -inkey ca.key
done
chmod 644 ca.crt ./*.crt ./*.smime ./*.xml
echo "make_pki: CA, $(wc -l <subjects.txt) identities and signed governance and permissions in $dir"
