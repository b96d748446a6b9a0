#!/usr/bin/env bash
# Makes a small certificate authority and one certificate per node, for [zenoh.tls]:
#
#   scripts/make-certs.sh DIR NAME=SUBJECT_ALT_NAMES ...
#   scripts/make-certs.sh certs master=IP:10.0.0.1,DNS:lab1 unit=IP:10.0.0.2
#
# writes DIR/ca.pem (root_ca of every node), DIR/ca.key (keep it off the nodes), and for
# each NAME: DIR/NAME.pem and DIR/NAME.key (certificate and private_key of that node). A
# listener's certificate must name the address connectors dial (verify_name = true). An
# existing DIR/ca.pem is reused, so nodes can be added later. Needs the openssl command.
set -euo pipefail
[ $# -ge 2 ] || { echo "usage: $0 DIR NAME=IP:ADDR[,DNS:NAME...] ..." >&2; exit 2; }
command -v openssl >/dev/null || { echo "make-certs: the openssl command is required (apt install openssl)" >&2; exit 1; }
dir=$1; shift
mkdir -p "$dir"
cd "$dir"
umask 077
if [ ! -f ca.pem ]; then
  openssl req -x509 -newkey ec -pkeyopt ec_paramgen_curve:P-256 -nodes -keyout ca.key -out ca.pem \
    -days 825 -subj "/CN=mimic lab CA" 2>/dev/null
fi
for spec in "$@"; do
  name=${spec%%=*}
  san=${spec#*=}
  [ "$name" != "$spec" ] && [ -n "$san" ] || { echo "make-certs: '$spec': expected NAME=IP:ADDR[,DNS:NAME]" >&2; exit 2; }
  openssl req -newkey ec -pkeyopt ec_paramgen_curve:P-256 -nodes -keyout "$name.key" -out "$name.csr" \
    -subj "/CN=$name" 2>/dev/null
  printf 'subjectAltName=%s\nbasicConstraints=CA:FALSE\nkeyUsage=digitalSignature\nextendedKeyUsage=serverAuth,clientAuth\n' \
    "$san" > "$name.ext"
  openssl x509 -req -in "$name.csr" -CA ca.pem -CAkey ca.key -CAcreateserial -out "$name.pem" -days 825 \
    -extfile "$name.ext" 2>/dev/null
  rm -f "$name.csr" "$name.ext"
done
chmod 644 ca.pem ./*.pem
