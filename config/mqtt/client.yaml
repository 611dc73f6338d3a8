# The studio's MQTT connection (mr_bridge/include/hs/mr/settings.hpp lists every key with its
# meaning and range). Not part of the parameter tree: deployment settings and where credentials are.
# `handover-studio serve --mqtt mqtt://HOST:PORT` overrides host and port.
host: 127.0.0.1
port: 1883
client_id: handover-studio
username: studio
# The password: the environment variable first, else the file (made by make_passwords.sh).
password_env: HS_MQTT_PASSWORD
password_file: "~/.config/handover-studio/mqtt/studio.pass"
tls:
  enabled: false      # or --mqtt mqtts://HOST:PORT
  ca_file: ""
  cert_file: ""
  key_file: ""
  verify: true
keepalive: 10
participant_distance: 0.5  # [m] a headset this close to the tracked person is theirs (its pose: the face)
backoff_min: 0.25
backoff_max: 5
paho_buffer: 4096
rates:
  state: 30
  overlay: 10
  cloud: 2
cloud:
  voxel: 0.02
  max_points: 4000
  chunk_points: 600
http:
  enabled: true
  bind: 0.0.0.0
  port: 8088
  public_host: ""     # the host name headsets use to reach this machine; empty: the broker host
  web_client: mr_bridge/web_client   # the reference headset client, served at /client/ (empty: off)
  ws_url: ""          # the broker's WebSockets URL the client link names; empty: ws://HOST:9001
anchor:
  file: ""            # a stored anchor (handover-studio anchor detect / set); wins over the manual one
  manual: false       # true: publish the pose below as the anchor (robot world in the headset frame)
  position: [0, 0, 0]
  rpy: [0, 0, 0]
