# The Verilated variants of the RTL blocks: ONE table, read by
#   - rtl/CMakeLists.txt, which builds the `bridge` ones into mrca_rtl (the
#     AT transactor's models, FST tracing) and writes, per block,
#     mrca_rtl_variants_<block>.hpp: their #includes and an X-macro list
#     MRCA_RTL_VARIANTS_<block>(X) of X(Model, Root, "K=V ...", key values...)
#     with the block's key parameters (MRCA_RTL_VARIANT_KEYS_<block>, in that
#     order), from which rtl/bridge/<block>_pins.cpp picks a run's model;
#   - regress/equiv/<block>.cmake, which builds the `equiv` ones into the
#     block's equivalence test (the test names the models).
# An entry: block, name (the model is V<block>_<name>), use (bridge, equiv or
# both), then the -G parameters as K=V. Every entry of a block sets each of
# its keys. (The CORDIC's equivalence models have their own table, with the
# golden parameters, in regress/equiv/cordic.cmake.)
# Included by each reader (no include guard: the table is a variable, and a
# directory's variables do not reach the others).

set(MRCA_RTL_VARIANT_KEYS_update_unit Pipelined TFracBits)
set(MRCA_RTL_VARIANT_KEYS_collision_unit Pipelined Policy TauQ8_8 Stages)
set(MRCA_RTL_VARIANT_KEYS_cordic Function Serial RotationsPerStage)
set(MRCA_RTL_VARIANT_KEYS_velocity_selector Policy Serial RotationsPerStage)
set(MRCA_RTL_VARIANT_KEYS_scheduler Policy NbrSelect NbrMaxNeighbours NbrRadius NbrRadiusNone MakeWay)
set(MRCA_RTL_VARIANT_KEYS_neighbour_select NMax MaxNeighbours Lanes GridBits)
set(MRCA_RTL_VARIANT_KEYS_scheduler_shared Policy NMax Controllers ReadCycles NbrSelect NbrMaxNeighbours NbrRadius
    NbrRadiusNone NbrLanes NbrGridBits NextFree MakeWay)

# The shared schedulers' selection keys: none, or the k nearest within 2 m.
set(_shs_all "NbrSelect=0 NbrMaxNeighbours=8 NbrRadius=0 NbrRadiusNone=1 NbrLanes=1 NbrGridBits=0")
set(_shs_k4 "NbrSelect=1 NbrMaxNeighbours=4 NbrRadius=4096 NbrRadiusNone=0")
set(_shs_k8 "NbrSelect=1 NbrMaxNeighbours=8 NbrRadius=4096 NbrRadiusNone=0")
set(_shs_thesis "T=1 R2=203004 R2Reached=203004 RightHandRule=0")

set(MRCA_RTL_VARIANTS
  # t_frac_bits 8: the rvo defaults (t = 26 is one 0.1 s control period).
  "update_unit        iter          both    Pipelined=0 TFracBits=0"
  "update_unit        pipe          both    Pipelined=1 TFracBits=0"
  "update_unit        iter_f8       both    Pipelined=0 TFracBits=8"
  "update_unit        pipe_f8       both    Pipelined=1 TFracBits=8"
  # The bridge's at the default horizon; the equivalence test also takes
  # the thesis policy at extreme horizons (its decision ignores tau, but
  # within_horizon is still compared). Stages: the pipelined unit's register
  # stages (collision_unit.stages; 3 is arch/fast_3.json's).
  "collision_unit     iter_thesis   bridge  Pipelined=0 Policy=0 TauQ8_8=1024 Stages=6"
  "collision_unit     iter_rvo      both    Pipelined=0 Policy=1 TauQ8_8=1024 Stages=6"
  "collision_unit     pipe_thesis   bridge  Pipelined=1 Policy=0 TauQ8_8=1024 Stages=6"
  "collision_unit     pipe_rvo      both    Pipelined=1 Policy=1 TauQ8_8=1024 Stages=6"
  "collision_unit     pipe_thesis_s3 bridge Pipelined=1 Policy=0 TauQ8_8=1024 Stages=3"
  "collision_unit     pipe_rvo_s3   both    Pipelined=1 Policy=1 TauQ8_8=1024 Stages=3"
  "collision_unit     pipe_rvo_s4   equiv   Pipelined=1 Policy=1 TauQ8_8=1024 Stages=4"
  "collision_unit     iter_thesis_tau0      equiv  Pipelined=0 Policy=0 TauQ8_8=0 Stages=6"
  "collision_unit     pipe_thesis_tau65535  equiv  Pipelined=1 Policy=0 TauQ8_8=65535 Stages=6"
  "collision_unit     pipe_thesis_tau65535_s5 equiv Pipelined=1 Policy=0 TauQ8_8=65535 Stages=5"
  # CORDIC and selector at the default CordicParams (16 iterations, 13 guard
  # bits, coarse rotation, gain compensation), both micro-architectures, and
  # the parallel one with 4 micro-rotations per register stage
  # (cordic.rotations_per_stage 4, arch/fast_3.json).
  "cordic             translate_par bridge  Function=0 Serial=0 RotationsPerStage=1"
  "cordic             translate_ser bridge  Function=0 Serial=1 RotationsPerStage=1"
  "cordic             rotate_par    bridge  Function=1 Serial=0 RotationsPerStage=1"
  "cordic             rotate_ser    bridge  Function=1 Serial=1 RotationsPerStage=1"
  "cordic             translate_par_r4 bridge Function=0 Serial=0 RotationsPerStage=4"
  "cordic             rotate_par_r4 bridge  Function=1 Serial=0 RotationsPerStage=4"
  "velocity_selector  thesis_par    both    Policy=0 Serial=0 RotationsPerStage=1"
  "velocity_selector  thesis_ser    both    Policy=0 Serial=1 RotationsPerStage=1"
  "velocity_selector  rvo_par       both    Policy=1 Serial=0 RotationsPerStage=1"
  "velocity_selector  rvo_ser       both    Policy=1 Serial=1 RotationsPerStage=1"
  "velocity_selector  thesis_par_r4 both    Policy=0 Serial=0 RotationsPerStage=4"
  "velocity_selector  rvo_par_r4    both    Policy=1 Serial=0 RotationsPerStage=4"
  # The scheduler with shared controllers and a state memory
  # (docs/rtl_scheduler_shared.md): C controllers of NMax robots, ReadCycles
  # per read burst; C = NMax, C = 1 with a two-cycle read, a C that does not
  # divide NMax, 256 robots on 16 controllers, and neighbour selection: the
  # 4 nearest within 2 m (all pairs, and the spatial grid), and
  # arch/swarm_256's 8 nearest within 2 m through 8 distance lanes;
  # interleaved dispatch unless NextFree=1. The bridge builds the small
  # ones and arch/swarm_256_16_controllers.json's (each 256-robot model
  # with tracing takes minutes to compile).
  "scheduler_shared   n16c4         both    Policy=1 NMax=16 Controllers=4 ReadCycles=1 ${_shs_all} NextFree=0 MakeWay=0"
  "scheduler_shared   thesis_n16c4  bridge  Policy=0 NMax=16 Controllers=4 ReadCycles=1 ${_shs_all} ${_shs_thesis} NextFree=0 MakeWay=0"
  "scheduler_shared   n16c16        equiv   Policy=1 NMax=16 Controllers=16 ReadCycles=1 ${_shs_all} NextFree=0 MakeWay=0"
  "scheduler_shared   n16c1r2       equiv   Policy=1 NMax=16 Controllers=1 ReadCycles=2 ${_shs_all} NextFree=0 MakeWay=0"
  "scheduler_shared   thesis_n9c3   equiv   Policy=0 NMax=9 Controllers=3 ReadCycles=1 ${_shs_all} ${_shs_thesis} NextFree=0 MakeWay=0"
  "scheduler_shared   n256c16       equiv   Policy=1 NMax=256 Controllers=16 ReadCycles=1 ${_shs_all} NextFree=0 MakeWay=0"
  "scheduler_shared   n16c4_nbr     both    Policy=1 NMax=16 Controllers=4 ReadCycles=1 ${_shs_k4} NbrLanes=1 NbrGridBits=0 NextFree=0 MakeWay=0"
  "scheduler_shared   n9c3_nbr_g2   equiv   Policy=1 NMax=9 Controllers=3 ReadCycles=1 ${_shs_k4} NbrLanes=1 NbrGridBits=2 NextFree=0 MakeWay=0"
  "scheduler_shared   n256c16_nbr_l8 equiv  Policy=1 NMax=256 Controllers=16 ReadCycles=1 ${_shs_k8} NbrLanes=8 NbrGridBits=0 NextFree=0 MakeWay=0"
  # next_free dispatch: 4 controllers of 16, and arch/swarm_256_16_controllers.json's shape.
  "scheduler_shared   n16c4_nf      both    Policy=1 NMax=16 Controllers=4 ReadCycles=1 ${_shs_all} NextFree=1 MakeWay=0"
  # rvo make way (make_way.enabled, its defaults): 4 controllers of 16.
  "scheduler_shared   n16c4_mw      both    Policy=1 NMax=16 Controllers=4 ReadCycles=1 ${_shs_all} NextFree=0 MakeWay=1"
  "scheduler_shared   n256c16_nbr_l8_nf both Policy=1 NMax=256 Controllers=16 ReadCycles=1 ${_shs_k8} NbrLanes=8 NbrGridBits=0 NextFree=1 MakeWay=0"
  # The scheduler with its robot controllers (docs/rtl_scheduler.md), NMax 8,
  # the parameters of golden::default_params(policy) that differ between the
  # policies (rtl/bridge/scheduler_pins.cpp checks the rest are defaults);
  # rvo_nbr selects each robot's 4 nearest within 2 m (4096 in Q5.11), the
  # configuration of regress/cosim's mixed runs with neighbour selection.
  "scheduler          rvo           both    Policy=1 NMax=8 NbrSelect=0 NbrMaxNeighbours=8 NbrRadius=0 NbrRadiusNone=1 MakeWay=0"
  "scheduler          thesis        both    Policy=0 NMax=8 T=1 R2=203004 R2Reached=203004 RightHandRule=0 NbrSelect=0 NbrMaxNeighbours=8 NbrRadius=0 NbrRadiusNone=1 MakeWay=0"
  "scheduler          rvo_nbr       both    Policy=1 NMax=8 NbrSelect=1 NbrMaxNeighbours=4 NbrRadius=4096 NbrRadiusNone=0 MakeWay=0"
  # rvo make way (make_way.enabled at its defaults; the accelerator top
  # tests it in regress/equiv, this one is the bridge's).
  "scheduler          rvo_mw        bridge  Policy=1 NMax=8 NbrSelect=0 NbrMaxNeighbours=8 NbrRadius=0 NbrRadiusNone=1 MakeWay=1"
  # The same through a neighbour-selection block of 3 distance lanes.
  "scheduler          rvo_nbr_l3    equiv   Policy=1 NMax=8 NbrSelect=1 NbrMaxNeighbours=4 NbrRadius=4096 NbrRadiusNone=0 NbrLanes=3 MakeWay=0"
  # ... and through the spatial grid of 16 x 16 cells.
  "scheduler          rvo_nbr_g4    equiv   Policy=1 NMax=8 NbrSelect=1 NbrMaxNeighbours=4 NbrRadius=4096 NbrRadiusNone=0 NbrGridBits=4 MakeWay=0"
  # Three target checkers shared by the 8 robots (groups of 3, 3 and 2).
  "scheduler          rvo_tc3       equiv   Policy=1 NMax=8 NbrSelect=0 NbrMaxNeighbours=8 NbrRadius=0 NbrRadiusNone=1 TargetCheckers=3 MakeWay=0"
  # Neighbour selection (docs/rtl_neighbour_select.md), the field tables' 8
  # neighbour slots; NMax 9 is not a power of two (ids and counters of
  # unequal widths). n64 and n64l8 are `mrca eval nbr --impl rtl`'s
  # (rtl/bridge/neighbour_select_pins.cpp takes the one with the
  # architecture's lanes).
  "neighbour_select   n16           equiv   NMax=16 MaxNeighbours=8 Lanes=1 GridBits=0"
  "neighbour_select   n9            equiv   NMax=9 MaxNeighbours=8 Lanes=1 GridBits=0"
  # Distance lanes: 4 of 16 (groups fill), 3 of 9 (n = 9 fills three groups,
  # other sizes leave the last one part empty).
  "neighbour_select   n16l4         equiv   NMax=16 MaxNeighbours=8 Lanes=4 GridBits=0"
  "neighbour_select   n9l3          equiv   NMax=9 MaxNeighbours=8 Lanes=3 GridBits=0"
  # The spatial grid: 16 x 16 cells, and 4 x 4 (crowded cells, borders).
  "neighbour_select   n16g4         equiv   NMax=16 MaxNeighbours=8 Lanes=1 GridBits=4"
  "neighbour_select   n9g2          equiv   NMax=9 MaxNeighbours=8 Lanes=1 GridBits=2"
  "neighbour_select   n64           bridge  NMax=64 MaxNeighbours=8 Lanes=1 GridBits=0"
  # `mrca eval nbr --impl rtl --arch arch/swarm_256.json`: its 8 lanes.
  "neighbour_select   n64l8         bridge  NMax=64 MaxNeighbours=8 Lanes=8 GridBits=0"
  "neighbour_select   n64g4         bridge  NMax=64 MaxNeighbours=8 Lanes=1 GridBits=4"
)

# mrca_rtl_variant_list(block use out): the entries of `block` built for
# `use` (bridge or equiv), each as "V<block>_<name> -GK=V ...".
function(mrca_rtl_variant_list block use out)
  set(_list "")
  foreach(_e IN LISTS MRCA_RTL_VARIANTS)
    separate_arguments(_f UNIX_COMMAND "${_e}")
    list(POP_FRONT _f _block _name _use)
    if(NOT _block STREQUAL block)
      continue()
    endif()
    if(NOT (_use STREQUAL "both" OR _use STREQUAL use))
      continue()
    endif()
    set(_item "V${_block}_${_name}")
    foreach(_kv IN LISTS _f)
      string(APPEND _item " -G${_kv}")
    endforeach()
    list(APPEND _list "${_item}")
  endforeach()
  set(${out} "${_list}" PARENT_SCOPE)
endfunction()

# mrca_rtl_variant_header(block use file): writes `file`, the includes and the
# X-macro list of the block's `use` entries (see above).
function(mrca_rtl_variant_header block use file)
  set(_inc "")
  set(_rows "")
  set(_built "")
  foreach(_e IN LISTS MRCA_RTL_VARIANTS)
    separate_arguments(_f UNIX_COMMAND "${_e}")
    list(POP_FRONT _f _block _name _use)
    if(NOT _block STREQUAL block OR NOT (_use STREQUAL "both" OR _use STREQUAL use))
      continue()
    endif()
    set(_model "V${_block}_${_name}")
    string(APPEND _inc "#include \"${_model}.h\"\n#include \"${_model}___024root.h\"\n")
    set(_values "")
    foreach(_key IN LISTS MRCA_RTL_VARIANT_KEYS_${block})
      set(_v "")
      foreach(_kv IN LISTS _f)
        if(_kv MATCHES "^${_key}=(.*)$")
          set(_v "${CMAKE_MATCH_1}")
        endif()
      endforeach()
      if(_v STREQUAL "")
        message(FATAL_ERROR "rtl/variants.cmake: ${_model} does not set ${_key}")
      endif()
      string(APPEND _values ", ${_v}")
    endforeach()
    list(JOIN _f " " _params)
    string(APPEND _rows "    X(${_model}, ${_model}___024root, \"${_params}\"${_values}) \\\n")
    if(_built STREQUAL "")
      set(_built "${_params}")
    else()
      string(APPEND _built "; ${_params}")
    endif()
  endforeach()
  list(JOIN MRCA_RTL_VARIANT_KEYS_${block} ", " _keys)
  file(GENERATE OUTPUT ${file} CONTENT
"// Generated from rtl/variants.cmake (the Verilated variants of ${block}); do not edit.
#pragma once
${_inc}
// X(Model, Root, \"parameters\", ${_keys})
#define MRCA_RTL_VARIANTS_${block}(X) \\
${_rows}
// The built parameter sets, for error messages.
#define MRCA_RTL_VARIANTS_${block}_BUILT \"${_built}\"
")
endfunction()
