# hs_mr: the Scene over MQTT.
