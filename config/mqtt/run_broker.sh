#!/usr/bin/env bash
# Starts the handover-studio broker in the foreground: fills in mosquitto.conf.in with the ports
# and the password file made by make_passwords.sh, then runs mosquitto on it. The one place the
# template is filled: the tests' brokers (LocalBroker, the web client's test) take their
# configuration from --config-only.
#
# Usage: config/mqtt/run_broker.sh [--mqtt-port N] [--ws-port N] [--bind ADDR] [--dir DIR]
#                                  [--tls-port N [--certs CERTDIR]] [--config-only]
#   defaults: MQTT 1883 on 127.0.0.1, WebSockets 9001, DIR as in make_passwords.sh
#   (created with fresh passwords when DIR/passwd does not exist yet); with --tls-port also MQTT
#   over TLS on ADDR:N with CERTDIR/ca.crt, server.crt, server.key (default DIR/certs, made by
#   make_certs.sh for localhost when missing; clients then trust CERTDIR/ca.crt). --config-only
#   writes DIR/mosquitto.conf and exits. $HS_MOSQUITTO names the broker binary (default: mosquitto).
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
mqtt_port=1883 ws_port=9001 bind=127.0.0.1 tls_port="" certs="" config_only=""
dir=${XDG_CONFIG_HOME:-$HOME/.config}/handover-studio/mqtt
while (($#)); do
  case $1 in
    --mqtt-port) mqtt_port=$2; shift 2 ;;
    --ws-port) ws_port=$2; shift 2 ;;
    --bind) bind=$2; shift 2 ;;
    --dir) dir=$2; shift 2 ;;
    --tls-port) tls_port=$2; shift 2 ;;
    --certs) certs=$2; shift 2 ;;
    --config-only) config_only=1; shift ;;
    *) echo "usage: $0 [--mqtt-port N] [--ws-port N] [--bind ADDR] [--dir DIR] [--tls-port N [--certs CERTDIR]] [--config-only]" >&2; exit 2 ;;
  esac
done
[[ -f $dir/passwd ]] || "$here/make_passwords.sh" "$dir"
# run as whoever starts it (as root mosquitto would switch to its own user, which cannot read DIR)
user_line="user $(id -un)"
tls_listener=""
if [[ -n $tls_port ]]; then
  certs=${certs:-$dir/certs}
  [[ -f $certs/server.crt ]] || "$here/make_certs.sh" "$certs"
  tls_listener="listener $tls_port $bind\nprotocol mqtt\ncafile $certs/ca.crt\ncertfile $certs/server.crt\nkeyfile $certs/server.key\ntls_version tlsv1.2"
fi
sed -e "s|@PASSWORD_FILE@|$dir/passwd|" -e "s|@ACL_FILE@|$here/acl|" -e "s|@USER_LINE@|$user_line|" \
    -e "s|@MQTT_PORT@|$mqtt_port|" -e "s|@MQTT_BIND@|$bind|" -e "s|@WS_PORT@|$ws_port|" -e "s|@TLS_LISTENER@|$tls_listener|" \
    "$here/mosquitto.conf.in" >"$dir/mosquitto.conf"
[[ -z $config_only ]] || exit 0
echo "run_broker: MQTT on $bind:$mqtt_port, WebSockets on port $ws_port${tls_port:+, MQTT over TLS on $bind:$tls_port (clients trust $certs/ca.crt)}; the studio's password: $dir/studio.pass"
broker=${HS_MOSQUITTO:-$(command -v mosquitto || echo /usr/sbin/mosquitto)}  # /usr/sbin may not be on a user's PATH
exec "$broker" -c "$dir/mosquitto.conf"
