#!/usr/bin/env bash
# Makes a TLS test set for <Server tls="on"> in DIR (docs/security.md): a
# cluster CA (ca.pem, ca-key.pem) and one certificate signed by it that
# every process of the session presents (node.pem, node-key.pem). P-256
# keys, valid for 30 days. For tests and trials only: the private keys are
# written unencrypted; a real cluster keeps its CA key off the nodes.
#   scripts/make-test-certificates.sh DIR
#   aura-launch ... --set Server.tls=on --set Server.certificate=DIR/node.pem \
#     --set Server.key=DIR/node-key.pem --set Server.ca=DIR/ca.pem
set -euo pipefail
[ $# -eq 1 ] || { echo "usage: $0 DIR" >&2; exit 2; }
command -v openssl >/dev/null || { echo "$0: needs the openssl command (apt-get install openssl)" >&2; exit 1; }
dir=$1
mkdir -p "$dir"
umask 077
key() { openssl genpkey -algorithm EC -pkeyopt ec_paramgen_curve:P-256 -out "$1" 2>/dev/null; }
key "$dir/ca-key.pem"
openssl req -x509 -new -key "$dir/ca-key.pem" -subj "/CN=Aura test CA" -days 30 \
  -addext "basicConstraints=critical,CA:TRUE" -addext "keyUsage=critical,keyCertSign,cRLSign" \
  -out "$dir/ca.pem" 2>/dev/null
key "$dir/node-key.pem"
openssl req -new -key "$dir/node-key.pem" -subj "/CN=Aura test node" -out "$dir/node.csr" 2>/dev/null
ext=$(mktemp)
trap 'rm -f "$ext" "$dir/node.csr"' EXIT
printf 'basicConstraints=CA:FALSE\nkeyUsage=digitalSignature\nextendedKeyUsage=serverAuth,clientAuth\n' > "$ext"
openssl x509 -req -in "$dir/node.csr" -CA "$dir/ca.pem" -CAkey "$dir/ca-key.pem" -CAcreateserial \
  -days 30 -extfile "$ext" -out "$dir/node.pem" 2>/dev/null
rm -f "$dir/ca.srl"
chmod 644 "$dir/ca.pem" "$dir/node.pem"
echo "$dir: ca.pem node.pem node-key.pem (test only: unencrypted keys)"
