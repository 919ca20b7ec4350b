# Every file format: the JSON model, OBJ (polygon meshes and free-form geometry), OFF, PLY,
# OpenMesh's .om, SVG and PNG pictures, STEP and IGES, and the one atomic writer they all write
# through. The knot data of grids and of quad meshes go through one codec (knot_codec.hpp).
# OCCT (STEP and IGES) is optional and confined to cad_occt.cpp; without it cad_none.cpp
# provides the same functions, which say that the build lacks them.
if(NURBSUB_WITH_OCCT)
  set(_nurbsub_cad_source cad_occt.cpp)
else()
  set(_nurbsub_cad_source cad_none.cpp)
endif()
# PNG pictures through cairo, likewise optional and confined to png_cairo.cpp.
if(NURBSUB_WITH_CAIRO)
  set(_nurbsub_png_source png_cairo.cpp)
else()
  set(_nurbsub_png_source png_none.cpp)
endif()
nurbsub_layer(formats
  SOURCES documents.cpp model.cpp json_model.cpp obj_freeform.cpp svg.cpp area_colour.cpp atomic_file.cpp
          mesh_files.cpp mesh_text.cpp mesh_om.cpp mesh_ply.cpp mesh_writers.cpp knot_codec.cpp json_read.cpp sharp_text.cpp
          cad.cpp ${_nurbsub_cad_source} ${_nurbsub_png_source} lsan_suppressions.cpp
  PUBLIC_DEPS nurbsub_mesh nurbsub_quad
  PRIVATE_DEPS nlohmann_json::nlohmann_json)
if(NURBSUB_WITH_OCCT)
  # OCCT's headers are for cad_occt.cpp only (SYSTEM: their warnings are not ours).
  set_source_files_properties(cad_occt.cpp PROPERTIES COMPILE_OPTIONS "-isystem;${OpenCASCADE_INCLUDE_DIR}")
  target_link_libraries(nurbsub_formats PRIVATE
    TKSTEP TKSTEPBase TKIGES TKXSBase TKTopAlgo TKBRep TKGeomBase TKG3d TKMath TKernel)
endif()
if(NURBSUB_WITH_CAIRO)
  target_link_libraries(nurbsub_formats PRIVATE PkgConfig::NURBSUB_CAIRO)
endif()
