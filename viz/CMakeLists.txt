# hs_viz: OpenGL renderer of Scenes, ImGui panels, plots, PNG output.
