# Every file format: the JSON model, OBJ (polygon meshes and free-form geometry), OFF, PLY,
# OpenMesh's .om, SVG plots, and the one atomic writer they all write through.
nurbsub_layer(formats
  SOURCES documents.cpp model.cpp json_model.cpp obj_freeform.cpp svg.cpp atomic_file.cpp
          mesh_files.cpp mesh_text.cpp mesh_om.cpp mesh_ply.cpp mesh_writers.cpp
  PUBLIC_DEPS nurbsub_mesh
  PRIVATE_DEPS nlohmann_json::nlohmann_json)
