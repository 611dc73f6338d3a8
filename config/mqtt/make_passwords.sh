#!/usr/bin/env bash
# Creates the broker's password file (hashed, mosquitto_passwd) and one file per user holding that
# user's password, for the users of config/mqtt/acl. Nothing is hard-coded: a password comes from
# the environment variable HS_MQTT_PASSWORD_<USER> (e.g. HS_MQTT_PASSWORD_OPERATOR) when it is set,
# else it is random. Passwords never appear on a command line.
#
# Usage: config/mqtt/make_passwords.sh [DIR]
#   DIR defaults to ${XDG_CONFIG_HOME:-$HOME/.config}/handover-studio/mqtt (outside the repository).
#   Writes DIR/passwd (for mosquitto) and DIR/<user>.pass (mode 600); existing files are replaced.
set -euo pipefail
dir=${1:-${XDG_CONFIG_HOME:-$HOME/.config}/handover-studio/mqtt}
users=(studio operator experimenter participant)

command -v mosquitto_passwd >/dev/null || { echo "make_passwords: mosquitto_passwd not found (apt install mosquitto)" >&2; exit 2; }
mkdir -p "$dir"
chmod 700 "$dir"
umask 077
plain="$dir/passwd"
: >"$plain"
for u in "${users[@]}"; do
  var="HS_MQTT_PASSWORD_${u^^}"
  pw=${!var:-}
  if [[ -z $pw ]]; then
    pw=$(head -c 24 /dev/urandom | base64 | tr -d '/+=\n' | head -c 24)
  fi
  printf '%s\n' "$pw" >"$dir/$u.pass"
  printf '%s:%s\n' "$u" "$pw" >>"$plain"
done
# hash the plain "user:password" lines in place
mosquitto_passwd -U "$plain"
echo "make_passwords: wrote $plain and ${users[*]/%/.pass} in $dir"
