#!/usr/bin/env bash
# Makes a private certificate authority and a broker certificate signed by it, for the broker's
# TLS listener (run_broker.sh --tls-port) and the clients' trust store (tls.ca_file in client.yaml).
# For a lab network; a site with its own PKI uses its certificates instead.
#
# Usage: config/mqtt/make_certs.sh DIR [HOST ...]
#   DIR: where ca.crt, ca.key, server.crt and server.key go (created; keys readable by the owner only)
#   HOST: names and addresses the broker is reached by (default: localhost 127.0.0.1)
set -euo pipefail
if (($# < 1)); then
  echo "usage: $0 DIR [HOST ...]" >&2
  exit 2
fi
dir=$1
shift
hosts=("$@")
((${#hosts[@]})) || hosts=(localhost 127.0.0.1)
command -v openssl >/dev/null || { echo "make_certs: openssl not found (apt install openssl)" >&2; exit 1; }
mkdir -p "$dir"
umask 077
san=""
for h in "${hosts[@]}"; do
  if [[ $h =~ ^[0-9.]+$ || $h == *:* ]]; then san+="IP:$h,"; else san+="DNS:$h,"; fi
done
san=${san%,}
openssl req -x509 -newkey rsa:2048 -nodes -days 825 -subj "/CN=handover-studio lab CA" \
  -keyout "$dir/ca.key" -out "$dir/ca.crt" 2>/dev/null
openssl req -newkey rsa:2048 -nodes -subj "/CN=${hosts[0]}" -keyout "$dir/server.key" -out "$dir/server.csr" 2>/dev/null
printf 'subjectAltName=%s\nextendedKeyUsage=serverAuth\n' "$san" >"$dir/server.ext"
openssl x509 -req -in "$dir/server.csr" -CA "$dir/ca.crt" -CAkey "$dir/ca.key" -CAcreateserial -days 825 \
  -extfile "$dir/server.ext" -out "$dir/server.crt" 2>/dev/null
rm -f "$dir/server.csr" "$dir/server.ext" "$dir/ca.srl"
chmod 644 "$dir/ca.crt" "$dir/server.crt"
echo "make_certs: $dir/ca.crt (give it to the clients), $dir/server.crt and server.key for the broker ($san)"
