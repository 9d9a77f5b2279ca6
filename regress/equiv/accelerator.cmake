# accelerator (rtl/src/accelerator.v: the scheduler, its robot controllers and
# the units wired directly: private per robot, rtl/src/unit_dispatch.v in
# front of each robot's collision units, or shared pools behind
# rtl/src/pool_arbiter.v): the whole accelerator in Verilog against
# `mrca eval step --impl tlm` (cycles; thesis_parallel, serial_cordic,
# all_shared, pipelined_shared, fast_3, ...) and the golden commands (label equiv),
# Verilator lint (label lint) and a Yosys elaboration check of the top (label synth).
set(TOP_RTL_DIR ${PROJECT_SOURCE_DIR}/rtl/src)
find_program(TOP_VERILATOR verilator HINTS ${VERILATOR_ROOT}/bin /usr/bin REQUIRED)
find_program(TOP_YOSYS yosys)

# accelerator_top: JSON Lines steps on stdin -> commands and cycles of the
# Verilated top (accelerator_top_main.cpp lists the models). NMax 8 with
# CdUnits 7 serves every N <= 8 as thesis_parallel's n-1 units: a batch holds
# n-1 beats, the arbiter gives them to units 0..n-2 (every unit is idle again
# before the next batch), so units past n-2 are never used.
add_executable(accelerator_top ${CMAKE_CURRENT_SOURCE_DIR}/accelerator_top_main.cpp)
set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/accelerator_top_main.cpp
  PROPERTIES COMPILE_OPTIONS "-Wall;-Wextra;-Wshadow")
target_include_directories(accelerator_top SYSTEM PRIVATE ${VERILATOR_ROOT}/include)
target_link_libraries(accelerator_top PRIVATE nlohmann_json::nlohmann_json)
set(_rvo "-GPolicy=1 -GTFracBits=8")
set(_thesis "-GPolicy=0 -GT=1 -GR2=203004 -GR2Reached=203004 -GRightHandRule=0 -GTFracBits=0")
set(_thesis_parallel "-GUmPipelined=0 -GCdPipelined=0 -GCdUnits=7 -GCordicSerial=0")
set(_serial_cordic "-GUmPipelined=1 -GCdPipelined=1 -GCdUnits=2 -GCordicSerial=1")
# Shared pools (pool_arbiter, clients the 8 controllers): arch/all_shared.json
# (one unit of each kind), arch/pipelined_shared.json (1 pipelined UM, 2
# pipelined CDs, per-robot selectors, 1 parallel CORDIC), and thesis_parallel
# with one pool of 2 iterative CDs instead of the private ones.
set(_all_shared "-GUmShared=1 -GUmPipelined=0 -GCdShared=1 -GCdUnits=1 -GCdPipelined=0 -GVsShared=1 -GCordicShared=1 -GCordicSerial=0")
set(_pipelined_shared "-GUmShared=1 -GUmPipelined=1 -GCdShared=1 -GCdUnits=2 -GCdPipelined=1 -GVsShared=0 -GCordicShared=1 -GCordicSerial=0")
# arch/fast_3.json: per robot a pipelined UM and a 3-stage CD, parallel CORDICs of 4
# micro-rotations per stage, the overlapped controller schedule; and
# all_shared's pools with the overlapped schedule (predictions queue behind
# the planners' work, so the controllers wait at S_PWAIT and S_BWAIT).
set(_fast_3 "-GUmPipelined=1 -GCdPipelined=1 -GCdStages=3 -GCdUnits=1 -GCordicSerial=0 -GCordicRotationsPerStage=4 -GCtrlOverlap=1")
foreach(_v IN ITEMS "rvo ${_rvo} ${_thesis_parallel}"
                    "thesis ${_thesis} ${_thesis_parallel}"
                    "rvo_cd2 ${_rvo} -GUmPipelined=0 -GCdPipelined=0 -GCdUnits=2 -GCordicSerial=0"
                    "rvo_serial_cordic ${_rvo} ${_serial_cordic}"
                    "thesis_serial_cordic ${_thesis} ${_serial_cordic}"
                    "rvo_all_shared ${_rvo} ${_all_shared}"
                    "thesis_all_shared ${_thesis} ${_all_shared}"
                    "rvo_pipelined_shared ${_rvo} ${_pipelined_shared}"
                    "thesis_pipelined_shared ${_thesis} ${_pipelined_shared}"
                    "rvo_cd_pool2 ${_rvo} -GUmPipelined=0 -GCdShared=1 -GCdPipelined=0 -GCdUnits=2 -GCordicSerial=0"
                    "rvo_fast_3 ${_rvo} ${_fast_3}"
                    "thesis_fast_3 ${_thesis} ${_fast_3}"
                    "rvo_all_shared_overlap ${_rvo} ${_all_shared} -GCtrlOverlap=1"
                    # make way on (golden make_way.enabled): thesis_parallel,
                    # all_shared's pools, fast_3's overlapped schedule.
                    "rvo_mw ${_rvo} ${_thesis_parallel} -GMakeWay=1"
                    "rvo_mw_all_shared ${_rvo} ${_all_shared} -GMakeWay=1"
                    "rvo_mw_fast_3 ${_rvo} ${_fast_3} -GMakeWay=1")
  separate_arguments(_f UNIX_COMMAND "${_v}")
  list(POP_FRONT _f _name)
  verilate(accelerator_top SOURCES ${TOP_RTL_DIR}/accelerator.v TOP_MODULE accelerator
    PREFIX Vaccelerator_${_name}
    VERILATOR_ARGS -Wall --assert --x-assign unique --x-initial unique -y ${TOP_RTL_DIR} -I${TOP_RTL_DIR} -GNMax=8 ${_f}
    OPT_FAST -O2)
endforeach()

# The suite finds the top's executable through ACCELERATOR_TOP.
mrca_add_python_tests(${CMAKE_CURRENT_SOURCE_DIR}/accelerator_top_test.py accelerator_top equiv 900
  ENVIRONMENT "ACCELERATOR_TOP=$<TARGET_FILE:accelerator_top>")

# Lint: both policies, NMax 1, 2, 8, both micro-architectures of every unit,
# fewer collision units than robots; the shared variants (all_shared and
# pipelined_shared, both policies; pools of several units of every kind,
# word-serial CORDIC; NMax 1 and 2 with every kind shared).
set(_cmd "")
foreach(_p IN ITEMS "-GPolicy=1" "-GPolicy=0 -GT=1 -GR2=203004 -GR2Reached=203004 -GRightHandRule=0 -GTFracBits=0"
    "-GNMax=1" "-GNMax=2 -GPolicy=0" "-GNMax=3 -GCdUnits=1"
    "-GUmPipelined=1 -GCdPipelined=1 -GCordicSerial=1 -GCdUnits=2"
    "${_rvo} ${_all_shared}" "${_thesis} ${_all_shared}"
    "${_rvo} ${_pipelined_shared}" "${_thesis} ${_pipelined_shared}"
    "-GUmShared=1 -GUmUnits=2 -GCdShared=1 -GCdUnits=3 -GVsShared=1 -GVsUnits=2 -GCordicShared=1 -GCordicUnits=2 -GCordicSerial=1"
    "-GNMax=1 ${_all_shared}" "-GNMax=2 -GPolicy=0 ${_all_shared}"
    "${_rvo} ${_fast_3}" "${_thesis} ${_fast_3}" "-GNMax=1 ${_fast_3}" "${_rvo} ${_all_shared} -GCtrlOverlap=1"
    "${_rvo} -GMakeWay=1" "${_rvo} ${_fast_3} -GMakeWay=1" "${_rvo} ${_all_shared} -GMakeWay=1")
  string(APPEND _cmd "${TOP_VERILATOR} --lint-only -Wall --assert -y ${TOP_RTL_DIR} --top-module accelerator ${_p} "
                     "${TOP_RTL_DIR}/accelerator.v && ")
endforeach()
string(APPEND _cmd "true")
add_test(NAME lint.accelerator COMMAND sh -c "${_cmd}")
set_tests_properties(lint.accelerator PROPERTIES LABELS lint TIMEOUT 300)

# Synthesis check of the whole top: Yosys elaborates and flattens it
# (`prep`: hierarchy, processes, no latch, no multiple or missing driver,
# check -assert), NMax 2, rvo, once with every unit wired to its robot and
# once with every unit in a shared pool behind its arbiter; ~10 s each.
# Each block's own tests map it to Xilinx 7-series cells (synth.<block>.*,
# cordic_synth, and `mrca synth` in the explore and spec suites); the top
# adds only wiring, so its full synth_xilinx (~2-4 min) is a target, not a
# test: `cmake --build build --target accelerator_synth` writes
# accelerator_synth_rvo.txt.
if(TOP_YOSYS)
  file(GLOB _top_srcs ${TOP_RTL_DIR}/*.v)
  set(_top_read "")
  foreach(_src IN LISTS _top_srcs)
    string(APPEND _top_read "read_verilog -defer -I${TOP_RTL_DIR} ${_src}\n")
  endforeach()
  foreach(_v IN ITEMS "rvo_wired -set Policy 1"
                      "rvo_pooled -set Policy 1 -set UmShared 1 -set CdShared 1 -set VsShared 1 -set CordicShared 1")
    separate_arguments(_f UNIX_COMMAND "${_v}")
    list(POP_FRONT _f _name)
    list(JOIN _f " " _chp)
    set(_ys "${_top_read}")
    string(APPEND _ys "chparam ${_chp} -set NMax 2 -set CdUnits 1 accelerator\n")
    string(APPEND _ys "prep -flatten -top accelerator\n")
    string(APPEND _ys "check -assert\n")
    string(APPEND _ys "select -assert-none t:$dlatch t:$adlatch t:$dlatchsr t:$_DLATCH_* t:$_DLATCHSR_*\n")
    string(APPEND _ys "select -assert-min 100 t:$*dff*\n")
    file(GENERATE OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/accelerator_check_${_name}.ys CONTENT "${_ys}")
    add_test(NAME synth.accelerator.${_name}_elaborates
      COMMAND ${TOP_YOSYS} -q -l ${CMAKE_CURRENT_BINARY_DIR}/accelerator_check_${_name}.log
              -s ${CMAKE_CURRENT_BINARY_DIR}/accelerator_check_${_name}.ys)
    set_tests_properties(synth.accelerator.${_name}_elaborates PROPERTIES LABELS "synth;lint" TIMEOUT 300)
  endforeach()
  # The full mapping: LUT, FF, DSP of the flattened top.
  set(_ys "${_top_read}")
  string(APPEND _ys "chparam -set Policy 1 -set NMax 2 -set CdUnits 1 accelerator\n")
  string(APPEND _ys "synth_xilinx -flatten -top accelerator\n")
  string(APPEND _ys "check -assert\n")
  string(APPEND _ys "select -assert-none t:LD*\n")
  string(APPEND _ys "tee -o ${CMAKE_CURRENT_BINARY_DIR}/accelerator_synth_rvo.txt stat\n")
  file(GENERATE OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/accelerator_synth_rvo.ys CONTENT "${_ys}")
  add_custom_target(accelerator_synth
    COMMAND ${TOP_YOSYS} -q -l ${CMAKE_CURRENT_BINARY_DIR}/accelerator_synth_rvo.log
            -s ${CMAKE_CURRENT_BINARY_DIR}/accelerator_synth_rvo.ys
    COMMENT "Yosys synth_xilinx of the whole accelerator (NMax 2, rvo; a few minutes)" VERBATIM)
endif()
