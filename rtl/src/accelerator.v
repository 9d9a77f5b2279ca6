// The whole accelerator in Verilog: the scheduler (rtl/src/scheduler.v, with
// its NMax robot controllers) wired straight to the units, no TLM in between
// (docs/rtl_accelerator.md, docs/interfaces.md). Each unit
// kind is either private to every robot or one shared pool, as the
// architecture file's `mapping` (docs/timing.md):
//   - update unit (UmPipelined: 0 iterative 8/8, 1 pipelined 4/1):
//     UmShared 0: one per robot, wired to its controller;
//     UmShared 1: one pool of UmUnits units behind pool_arbiter;
//   - collision unit (CdPipelined: 0 iterative 10/10, 1 pipelined
//     CdStages/1, CdStages 3..6 the TLM's collision_unit.stages):
//     CdShared 0: CdUnits per robot behind unit_dispatch, which grants each
//     of the controller's CD beats to the unit the TLM arbiter would pick at
//     that edge (fewest in flight, lowest index) and returns the results in
//     request order;
//     CdShared 1: one pool of CdUnits units behind pool_arbiter;
//   - velocity selector (with its own translate and rotate CORDIC cores: the
//     thesis' two IPs; it is no client of the CORDIC pools below):
//     VsShared 0: one per robot; VsShared 1: a pool of VsUnits;
//   - CORDIC, the controllers' translate (Function 0) and rotate (Function 1)
//     channels: CordicShared 0: one core of each per robot; CordicShared 1:
//     a pool of CordicUnits translate cores and one of CordicUnits rotate
//     cores, each behind its own pool_arbiter (the TLM's two arbiters per
//     CORDIC pool). A rotate beat is x, y (TDATA[31:0], the cartesian
//     channel) and phase (TDATA[47:32]); the core joins the two channels, so
//     the phase channel's TVALID is held high and the cartesian TVALID alone
//     carries the beat (TREADY then never depends on the beat's own TVALID).
// A pool's clients are the NMax controllers (client i = robot i), so the
// scheduler's flattened channel vectors are the arbiter's client side as
// they are. A private kind takes count 1 for UM, VS and CORDIC (a controller
// has at most one such request outstanding, so a second private unit would
// never work; the TLM's arbiter would always pick unit 0).
// The CORDIC cores run the default CordicParams (16 iterations, 13 guard
// bits, coarse rotation, gain compensation); CordicSerial picks parallel (0)
// or word-serial (1) for all of them, the selectors' included, and
// CordicRotationsPerStage the parallel cores' micro-rotations per register
// stage (the TLM's cordic.rotations_per_stage).
//
// TLM architectures this equals at the pins, cycle for cycle, when NMax = n
// robots run a step (regress/equiv/accelerator_top_test.py):
//   thesis_parallel (default):  UmPipelined 0, CdPipelined 0, CdUnits n-1,
//                               CordicSerial 0, all private;
//   arch/serial_cordic.json:    UmPipelined 1, CdPipelined 1, CdUnits 2,
//                               CordicSerial 1, all private;
//   arch/all_shared.json:       UmShared, CdShared, VsShared, CordicShared
//                               1, one unit each, iterative UM and CD,
//                               parallel CORDIC;
//   arch/pipelined_shared.json: UmShared 1 (1 pipelined), CdShared 1
//                               (2 pipelined), VsShared 0, CordicShared 1
//                               (1 parallel);
// where the TLM's velocity selectors, like these, have CORDIC cores of their
// own and the CORDIC pools serve the path planners only
// (docs/rtl_accelerator.md "Shared pools").
//
// Ports: the scheduler's step and commands channels (s_axis_step_*,
// m_axis_commands_*, docs/rtl_scheduler.md). Reset: synchronous,
// active low, everything.
`default_nettype none

module accelerator #(
  parameter integer NMax            = 8,
  parameter integer Policy          = 1,        // 0 thesis, 1 rvo
  parameter integer T               = 26,       // [1]
  parameter [31:0]  R2              = 32'd429496,   // [0x318FC]
  parameter [31:0]  R2Reached       = 32'd352741,   // [0x318FC]
  parameter [31:0]  R2Level0        = 32'd241592,   // rvo: at most these against a slower candidate (robot_controller.v)
  parameter [31:0]  R2Level1        = 32'd251761,
  parameter [31:0]  R2Level2        = 32'd305765,
  parameter [31:0]  R2Level3        = 32'd365009,
  parameter [31:0]  NearR2          = 32'd4194304,
  parameter integer FreeStepsK      = 8,
  parameter integer MaxIterations   = 80,
  parameter integer RightHandRule   = 1,        // [0]
  parameter integer VMax            = 819,
  parameter integer GainQ8_8        = 256,
  parameter integer Bias            = 2860,
  parameter integer WaitSteps       = 5,        // rvo detour (robot_controller.v)
  parameter integer DetourSteps     = 10,
  parameter integer DetourBias      = 12868,
  parameter integer MakeWay         = 0,        // rvo make way (robot_controller.v; 0: off)
  parameter [31:0]  MakeWayReachR2  = 32'd1509949,
  parameter [31:0]  MakeWayLineR2   = 32'd513802,
  parameter integer MakeWayOffset   = 410,
  parameter integer RvoTable        = 65,
  parameter integer Tolerance       = 102,
  parameter integer SchedulerCycles = 2,
  parameter integer TargetCheckers  = 0,   // 0: one per robot; K: K shared (scheduler.v)
  // Neighbour selection in the scheduler (rtl/src/scheduler.v; 0: every robot).
  parameter integer NbrSelect        = 0,
  parameter integer NbrMaxNeighbours = 8,
  parameter integer NbrRadius        = 0,
  parameter integer NbrRadiusNone    = 1,
  parameter integer NbrLanes         = 1,
  parameter integer NbrGridBits      = 0,  // neighbour_select's spatial grid (scheduler.v)
  parameter integer CtrlOverlap      = 0,  // controllers' schedule: 1 overlapped (scheduler.v)
  // The units.
  parameter integer UmPipelined     = 0,
  parameter integer UmShared        = 0,        // 0 per robot, 1 one pool
  parameter integer UmUnits         = 1,        // per robot 1; pool size
  parameter integer TFracBits       = 8,        // UM t fraction bits: rvo 8 [0]
  parameter integer CdPipelined     = 0,
  parameter integer CdStages        = 6,        // pipelined: register stages = latency, 3..6
  parameter integer CdShared        = 0,
  parameter integer CdUnits         = (NMax > 1) ? NMax - 1 : 1,  // per robot or pool size, >= 1
  parameter integer TauQ8_8         = 1024,     // CD rvo horizon
  parameter integer VsShared        = 0,
  parameter integer VsUnits         = 1,
  parameter integer CordicSerial    = 0,
  parameter integer CordicRotationsPerStage = 1,  // parallel: micro-rotations per register stage, 1..16
  parameter integer CordicShared    = 0,
  parameter integer CordicUnits     = 1
) (
  input  wire                 aclk,
  input  wire                 aresetn,  // synchronous, active low

  input  wire                 s_axis_step_tvalid,
  output wire                 s_axis_step_tready,
  input  wire [NMax*144-1:0]  s_axis_step_tdata,
  input  wire [15:0]          s_axis_step_tuser,
  input  wire                 s_axis_step_tlast,

  output wire                 m_axis_commands_tvalid,
  input  wire                 m_axis_commands_tready,
  output wire [NMax*80-1:0]   m_axis_commands_tdata,
  output wire [15:0]          m_axis_commands_tuser,
  output wire                 m_axis_commands_tlast
);

`include "mrca_axis_fields.vh"

  // Request / response TDATA widths of each unit kind.
  localparam integer UmRqW = UpdateUnitRequestW;
  localparam integer UmRsW = UpdateUnitResponseW;
  localparam integer CdRqW = CollisionUnitRequestW;
  localparam integer CdRsW = CollisionUnitResponseW;
  localparam integer VsRqW = VelocitySelectorRequestW;
  localparam integer VsRsW = VelocitySelectorResponseW;
  localparam integer TrRqW = CordicTranslateRequestW;
  localparam integer TrRsW = CordicTranslateResponseW;
  localparam integer RoRqW = CordicRotateRequestW;
  localparam integer RoRsW = CordicRotateResponseW;
  generate
    if (CdUnits < 1 || CdUnits > 255) begin : g_bad_cd_units
      initial begin
        $display("%%Error: accelerator: CdUnits must lie in 1..255");
        $finish;
      end
    end
    if (UmUnits < 1 || UmUnits > 255 || VsUnits < 1 || VsUnits > 255 || CordicUnits < 1 || CordicUnits > 255) begin : g_bad_units
      initial begin
        $display("%%Error: accelerator: UmUnits, VsUnits and CordicUnits must lie in 1..255");
        $finish;
      end
    end
    if ((UmShared == 0 && UmUnits != 1) || (VsShared == 0 && VsUnits != 1) ||
        (CordicShared == 0 && CordicUnits != 1)) begin : g_bad_private
      initial begin
        $display("%%Error: accelerator: a private update unit, selector or CORDIC is one unit per robot");
        $finish;
      end
    end
  endgenerate

  // In flight per pool unit at most (pool_arbiter's Depth), so that it never
  // binds (the TLM has no such limit): before an edge E a unit of latency L
  // (II 1) holds the requests it took at E-L-1 .. E-1 (the oldest result is
  // delivered at E, counted until after E: L+1), and at E it can get a
  // first- and a second-round grant: L+3. No client has more than one
  // request outstanding (n-1 for the collision unit), which bounds it too.
  // A selector holds one selection and the next one accepted as its result
  // is taken.
  localparam integer CdOut   = (NMax > 1) ? NMax * (NMax - 1) : 1;
  localparam integer UmLat   = (UmPipelined != 0) ? UpdateUnitPipelinedLatency : UpdateUnitIterativeLatency;
  localparam integer CdLat   = (CdPipelined != 0) ? CdStages : CollisionUnitIterativeLatency;
  localparam integer VsLat   = VelocitySelectorFsmLatency;
  // The CORDICs run at the default CordicParams (16 iterations).
  localparam integer CoLat   = (CordicSerial != 0) ? CordicWordSerialLatency
                             : (CordicIterationsDefault + CordicRotationsPerStage - 1) / CordicRotationsPerStage + 2;
  localparam integer UmDepth = (NMax < UmLat + 3) ? NMax : UmLat + 3;
  localparam integer CdDepth = (CdOut < CdLat + 3) ? CdOut : CdLat + 3;
  localparam integer VsDepth = (NMax < VsLat + 2) ? NMax : VsLat + 2;
  localparam integer CoDepth = (NMax < CoLat + 3) ? NMax : CoLat + 3;

  // Controller r's channels (slices as in scheduler.v).
  wire [NMax-1:0]      um_rq_v, um_rq_r, um_rq_l, um_rs_v, um_rs_r, um_rs_l;
  wire [NMax*UmRqW-1:0] um_rq_d;
  wire [NMax*16-1:0]  um_rq_u, um_rs_u;
  wire [NMax*UmRsW-1:0] um_rs_d;
  wire [NMax-1:0]      cd_rq_v, cd_rq_r, cd_rq_l, cd_rs_v, cd_rs_r, cd_rs_l;
  wire [NMax*CdRqW-1:0] cd_rq_d;
  wire [NMax*16-1:0]  cd_rq_u, cd_rs_u;
  wire [NMax*CdRsW-1:0] cd_rs_d;
  wire [NMax-1:0]      vs_rq_v, vs_rq_r, vs_rq_l, vs_rs_v, vs_rs_r, vs_rs_l;
  wire [NMax*VsRqW-1:0] vs_rq_d;
  wire [NMax*16-1:0]  vs_rq_u, vs_rs_u;
  wire [NMax*VsRsW-1:0] vs_rs_d;
  wire [NMax-1:0]      translate_rq_v, translate_rq_r, translate_rq_l, translate_rs_v, translate_rs_r, translate_rs_l;
  wire [NMax*TrRqW-1:0] translate_rq_d;
  wire [NMax*16-1:0]  translate_rq_u, translate_rs_u;
  wire [NMax*TrRsW-1:0] translate_rs_d;
  wire [NMax-1:0]      rotate_rq_v, rotate_rq_r, rotate_rq_l, rotate_rs_v, rotate_rs_r, rotate_rs_l;
  wire [NMax*RoRqW-1:0] rotate_rq_d;
  wire [NMax*16-1:0]  rotate_rq_u, rotate_rs_u;
  wire [NMax*RoRsW-1:0] rotate_rs_d;

  scheduler #(
    .NMax(NMax), .Policy(Policy), .T(T), .R2(R2), .R2Reached(R2Reached), .R2Level0(R2Level0), .R2Level1(R2Level1),
    .R2Level2(R2Level2), .R2Level3(R2Level3), .NearR2(NearR2), .FreeStepsK(FreeStepsK),
    .MaxIterations(MaxIterations), .RightHandRule(RightHandRule), .VMax(VMax), .GainQ8_8(GainQ8_8),
    .Bias(Bias), .WaitSteps(WaitSteps), .DetourSteps(DetourSteps), .DetourBias(DetourBias),
    .MakeWay(MakeWay), .MakeWayReachR2(MakeWayReachR2), .MakeWayLineR2(MakeWayLineR2),
    .MakeWayOffset(MakeWayOffset),
    .RvoTable(RvoTable), .Tolerance(Tolerance), .SchedulerCycles(SchedulerCycles), .TargetCheckers(TargetCheckers),
    .NbrSelect(NbrSelect), .NbrMaxNeighbours(NbrMaxNeighbours), .NbrRadius(NbrRadius),
    .NbrRadiusNone(NbrRadiusNone), .NbrLanes(NbrLanes), .NbrGridBits(NbrGridBits), .CtrlOverlap(CtrlOverlap)
  ) u_scheduler (
    .aclk(aclk), .aresetn(aresetn),
    .s_axis_step_tvalid(s_axis_step_tvalid), .s_axis_step_tready(s_axis_step_tready),
    .s_axis_step_tdata(s_axis_step_tdata), .s_axis_step_tuser(s_axis_step_tuser),
    .s_axis_step_tlast(s_axis_step_tlast),
    .m_axis_commands_tvalid(m_axis_commands_tvalid), .m_axis_commands_tready(m_axis_commands_tready),
    .m_axis_commands_tdata(m_axis_commands_tdata), .m_axis_commands_tuser(m_axis_commands_tuser),
    .m_axis_commands_tlast(m_axis_commands_tlast),
    .m_axis_um_tvalid(um_rq_v), .m_axis_um_tready(um_rq_r), .m_axis_um_tdata(um_rq_d),
    .m_axis_um_tuser(um_rq_u), .m_axis_um_tlast(um_rq_l),
    .s_axis_um_tvalid(um_rs_v), .s_axis_um_tready(um_rs_r), .s_axis_um_tdata(um_rs_d),
    .s_axis_um_tuser(um_rs_u), .s_axis_um_tlast(um_rs_l),
    .m_axis_cd_tvalid(cd_rq_v), .m_axis_cd_tready(cd_rq_r), .m_axis_cd_tdata(cd_rq_d),
    .m_axis_cd_tuser(cd_rq_u), .m_axis_cd_tlast(cd_rq_l),
    .s_axis_cd_tvalid(cd_rs_v), .s_axis_cd_tready(cd_rs_r), .s_axis_cd_tdata(cd_rs_d),
    .s_axis_cd_tuser(cd_rs_u), .s_axis_cd_tlast(cd_rs_l),
    .m_axis_vs_tvalid(vs_rq_v), .m_axis_vs_tready(vs_rq_r), .m_axis_vs_tdata(vs_rq_d),
    .m_axis_vs_tuser(vs_rq_u), .m_axis_vs_tlast(vs_rq_l),
    .s_axis_vs_tvalid(vs_rs_v), .s_axis_vs_tready(vs_rs_r), .s_axis_vs_tdata(vs_rs_d),
    .s_axis_vs_tuser(vs_rs_u), .s_axis_vs_tlast(vs_rs_l),
    .m_axis_translate_tvalid(translate_rq_v), .m_axis_translate_tready(translate_rq_r), .m_axis_translate_tdata(translate_rq_d),
    .m_axis_translate_tuser(translate_rq_u), .m_axis_translate_tlast(translate_rq_l),
    .s_axis_translate_tvalid(translate_rs_v), .s_axis_translate_tready(translate_rs_r), .s_axis_translate_tdata(translate_rs_d),
    .s_axis_translate_tuser(translate_rs_u), .s_axis_translate_tlast(translate_rs_l),
    .m_axis_rotate_tvalid(rotate_rq_v), .m_axis_rotate_tready(rotate_rq_r), .m_axis_rotate_tdata(rotate_rq_d),
    .m_axis_rotate_tuser(rotate_rq_u), .m_axis_rotate_tlast(rotate_rq_l),
    .s_axis_rotate_tvalid(rotate_rs_v), .s_axis_rotate_tready(rotate_rs_r), .s_axis_rotate_tdata(rotate_rs_d),
    .s_axis_rotate_tuser(rotate_rs_u), .s_axis_rotate_tlast(rotate_rs_l)
  );

  genvar r, k;
  generate
    // --- update units ----------------------------------------------------------
    // The unit-side wires of a kind are NU wide: NMax private units (robot r's
    // at slice r, wired to controller r) or the pool's units behind its arbiter.
    localparam integer NUm = (UmShared != 0) ? UmUnits : NMax;
    wire [NUm-1:0]     umu_rq_v, umu_rq_r, umu_rq_l, umu_rs_v, umu_rs_r, umu_rs_l;
    wire [NUm*UmRqW-1:0] umu_rq_d;
    wire [NUm*16-1:0]  umu_rq_u, umu_rs_u;
    wire [NUm*UmRsW-1:0]  umu_rs_d;
    if (UmShared != 0) begin : g_um_pool
      pool_arbiter #(.Clients(NMax), .Units(UmUnits), .InW(UmRqW), .OutW(UmRsW), .Depth(UmDepth)) u_arbiter (
        .aclk(aclk), .aresetn(aresetn),
        .s_axis_req_tvalid(um_rq_v), .s_axis_req_tready(um_rq_r), .s_axis_req_tdata(um_rq_d),
        .s_axis_req_tuser(um_rq_u), .s_axis_req_tlast(um_rq_l),
        .m_axis_req_tvalid(umu_rq_v), .m_axis_req_tready(umu_rq_r), .m_axis_req_tdata(umu_rq_d),
        .m_axis_req_tuser(umu_rq_u), .m_axis_req_tlast(umu_rq_l),
        .s_axis_res_tvalid(umu_rs_v), .s_axis_res_tready(umu_rs_r), .s_axis_res_tdata(umu_rs_d),
        .s_axis_res_tuser(umu_rs_u), .s_axis_res_tlast(umu_rs_l),
        .m_axis_res_tvalid(um_rs_v), .m_axis_res_tready(um_rs_r), .m_axis_res_tdata(um_rs_d),
        .m_axis_res_tuser(um_rs_u), .m_axis_res_tlast(um_rs_l)
      );
    end else begin : g_um_private
      assign umu_rq_v = um_rq_v;  assign um_rq_r = umu_rq_r;  assign umu_rq_d = um_rq_d;
      assign umu_rq_u = um_rq_u;  assign umu_rq_l = um_rq_l;
      assign um_rs_v = umu_rs_v;  assign umu_rs_r = um_rs_r;  assign um_rs_d = umu_rs_d;
      assign um_rs_u = umu_rs_u;  assign um_rs_l = umu_rs_l;
    end
    for (k = 0; k < NUm; k = k + 1) begin : g_um
      update_unit #(.Pipelined(UmPipelined), .TFracBits(TFracBits)) u_um (
        .aclk(aclk), .aresetn(aresetn),
        .s_axis_state_tvalid(umu_rq_v[k]), .s_axis_state_tready(umu_rq_r[k]),
        .s_axis_state_tdata(umu_rq_d[k*UmRqW +: UmRqW]), .s_axis_state_tuser(umu_rq_u[k*16 +: 16]),
        .s_axis_state_tlast(umu_rq_l[k]),
        .m_axis_prediction_tvalid(umu_rs_v[k]), .m_axis_prediction_tready(umu_rs_r[k]),
        .m_axis_prediction_tdata(umu_rs_d[k*UmRsW +: UmRsW]), .m_axis_prediction_tuser(umu_rs_u[k*16 +: 16]),
        .m_axis_prediction_tlast(umu_rs_l[k])
      );
    end

    // --- collision units -------------------------------------------------------
    localparam integer NCd = (CdShared != 0) ? CdUnits : NMax * CdUnits;
    wire [NCd-1:0]     cdu_rq_v, cdu_rq_r, cdu_rq_l, cdu_rs_v, cdu_rs_r, cdu_rs_l;
    wire [NCd*CdRqW-1:0] cdu_rq_d;
    wire [NCd*16-1:0]  cdu_rq_u, cdu_rs_u;
    wire [NCd*CdRsW-1:0] cdu_rs_d;
    if (CdShared != 0) begin : g_cd_pool
      pool_arbiter #(.Clients(NMax), .Units(CdUnits), .InW(CdRqW), .OutW(CdRsW), .Depth(CdDepth)) u_arbiter (
        .aclk(aclk), .aresetn(aresetn),
        .s_axis_req_tvalid(cd_rq_v), .s_axis_req_tready(cd_rq_r), .s_axis_req_tdata(cd_rq_d),
        .s_axis_req_tuser(cd_rq_u), .s_axis_req_tlast(cd_rq_l),
        .m_axis_req_tvalid(cdu_rq_v), .m_axis_req_tready(cdu_rq_r), .m_axis_req_tdata(cdu_rq_d),
        .m_axis_req_tuser(cdu_rq_u), .m_axis_req_tlast(cdu_rq_l),
        .s_axis_res_tvalid(cdu_rs_v), .s_axis_res_tready(cdu_rs_r), .s_axis_res_tdata(cdu_rs_d),
        .s_axis_res_tuser(cdu_rs_u), .s_axis_res_tlast(cdu_rs_l),
        .m_axis_res_tvalid(cd_rs_v), .m_axis_res_tready(cd_rs_r), .m_axis_res_tdata(cd_rs_d),
        .m_axis_res_tuser(cd_rs_u), .m_axis_res_tlast(cd_rs_l)
      );
    end else begin : g_cd_private
      // Robot r's units are r*CdUnits .. r*CdUnits + CdUnits - 1.
      for (r = 0; r < NMax; r = r + 1) begin : g_robot
        unit_dispatch #(.Units(CdUnits), .InW(CdRqW), .OutW(CdRsW), .Depth((NMax > 1) ? NMax - 1 : 1)) u_dispatch (
          .aclk(aclk), .aresetn(aresetn),
          .s_axis_req_tvalid(cd_rq_v[r]), .s_axis_req_tready(cd_rq_r[r]),
          .s_axis_req_tdata(cd_rq_d[r*CdRqW +: CdRqW]), .s_axis_req_tuser(cd_rq_u[r*16 +: 16]),
          .s_axis_req_tlast(cd_rq_l[r]),
          .m_axis_req_tvalid(cdu_rq_v[r*CdUnits +: CdUnits]), .m_axis_req_tready(cdu_rq_r[r*CdUnits +: CdUnits]),
          .m_axis_req_tdata(cdu_rq_d[r*CdUnits*CdRqW +: CdUnits*CdRqW]),
          .m_axis_req_tuser(cdu_rq_u[r*CdUnits*16 +: CdUnits*16]), .m_axis_req_tlast(cdu_rq_l[r*CdUnits +: CdUnits]),
          .s_axis_res_tvalid(cdu_rs_v[r*CdUnits +: CdUnits]), .s_axis_res_tready(cdu_rs_r[r*CdUnits +: CdUnits]),
          .s_axis_res_tdata(cdu_rs_d[r*CdUnits*CdRsW +: CdUnits*CdRsW]),
          .s_axis_res_tuser(cdu_rs_u[r*CdUnits*16 +: CdUnits*16]), .s_axis_res_tlast(cdu_rs_l[r*CdUnits +: CdUnits]),
          .m_axis_res_tvalid(cd_rs_v[r]), .m_axis_res_tready(cd_rs_r[r]),
          .m_axis_res_tdata(cd_rs_d[r*CdRsW +: CdRsW]), .m_axis_res_tuser(cd_rs_u[r*16 +: 16]),
          .m_axis_res_tlast(cd_rs_l[r])
        );
      end
    end
    for (k = 0; k < NCd; k = k + 1) begin : g_cd
      collision_unit #(.Pipelined(CdPipelined), .Stages(CdStages), .Policy(Policy), .TauQ8_8(TauQ8_8)) u_cd (
        .aclk(aclk), .aresetn(aresetn),
        .s_axis_pair_tvalid(cdu_rq_v[k]), .s_axis_pair_tready(cdu_rq_r[k]),
        .s_axis_pair_tdata(cdu_rq_d[k*CdRqW +: CdRqW]), .s_axis_pair_tuser(cdu_rq_u[k*16 +: 16]),
        .s_axis_pair_tlast(cdu_rq_l[k]),
        .m_axis_result_tvalid(cdu_rs_v[k]), .m_axis_result_tready(cdu_rs_r[k]),
        .m_axis_result_tdata(cdu_rs_d[k*CdRsW +: CdRsW]), .m_axis_result_tuser(cdu_rs_u[k*16 +: 16]),
        .m_axis_result_tlast(cdu_rs_l[k])
      );
    end

    // --- velocity selectors ----------------------------------------------------
    localparam integer NVs = (VsShared != 0) ? VsUnits : NMax;
    wire [NVs-1:0]     vsu_rq_v, vsu_rq_r, vsu_rq_l, vsu_rs_v, vsu_rs_r, vsu_rs_l;
    wire [NVs*VsRqW-1:0]  vsu_rq_d;
    wire [NVs*16-1:0]  vsu_rq_u, vsu_rs_u;
    wire [NVs*VsRsW-1:0]  vsu_rs_d;
    if (VsShared != 0) begin : g_vs_pool
      pool_arbiter #(.Clients(NMax), .Units(VsUnits), .InW(VsRqW), .OutW(VsRsW), .Depth(VsDepth)) u_arbiter (
        .aclk(aclk), .aresetn(aresetn),
        .s_axis_req_tvalid(vs_rq_v), .s_axis_req_tready(vs_rq_r), .s_axis_req_tdata(vs_rq_d),
        .s_axis_req_tuser(vs_rq_u), .s_axis_req_tlast(vs_rq_l),
        .m_axis_req_tvalid(vsu_rq_v), .m_axis_req_tready(vsu_rq_r), .m_axis_req_tdata(vsu_rq_d),
        .m_axis_req_tuser(vsu_rq_u), .m_axis_req_tlast(vsu_rq_l),
        .s_axis_res_tvalid(vsu_rs_v), .s_axis_res_tready(vsu_rs_r), .s_axis_res_tdata(vsu_rs_d),
        .s_axis_res_tuser(vsu_rs_u), .s_axis_res_tlast(vsu_rs_l),
        .m_axis_res_tvalid(vs_rs_v), .m_axis_res_tready(vs_rs_r), .m_axis_res_tdata(vs_rs_d),
        .m_axis_res_tuser(vs_rs_u), .m_axis_res_tlast(vs_rs_l)
      );
    end else begin : g_vs_private
      assign vsu_rq_v = vs_rq_v;  assign vs_rq_r = vsu_rq_r;  assign vsu_rq_d = vs_rq_d;
      assign vsu_rq_u = vs_rq_u;  assign vsu_rq_l = vs_rq_l;
      assign vs_rs_v = vsu_rs_v;  assign vsu_rs_r = vs_rs_r;  assign vs_rs_d = vsu_rs_d;
      assign vs_rs_u = vsu_rs_u;  assign vs_rs_l = vsu_rs_l;
    end
    for (k = 0; k < NVs; k = k + 1) begin : g_vs
      velocity_selector #(.Policy(Policy), .Serial(CordicSerial), .RotationsPerStage(CordicRotationsPerStage)) u_vs (
        .aclk(aclk), .aresetn(aresetn),
        .s_axis_candidate_tvalid(vsu_rq_v[k]), .s_axis_candidate_tready(vsu_rq_r[k]),
        .s_axis_candidate_tdata(vsu_rq_d[k*VsRqW +: VsRqW]), .s_axis_candidate_tuser(vsu_rq_u[k*16 +: 16]),
        .s_axis_candidate_tlast(vsu_rq_l[k]),
        .m_axis_velocity_tvalid(vsu_rs_v[k]), .m_axis_velocity_tready(vsu_rs_r[k]),
        .m_axis_velocity_tdata(vsu_rs_d[k*VsRsW +: VsRsW]), .m_axis_velocity_tuser(vsu_rs_u[k*16 +: 16]),
        .m_axis_velocity_tlast(vsu_rs_l[k])
      );
    end

    // --- CORDIC: translate and rotate ------------------------------------------
    localparam integer NCo = (CordicShared != 0) ? CordicUnits : NMax;
    wire [NCo-1:0]     tru_rq_v, tru_rq_r, tru_rq_l, tru_rs_v, tru_rs_r, tru_rs_l;
    wire [NCo*TrRqW-1:0]  tru_rq_d;
    wire [NCo*16-1:0]  tru_rq_u, tru_rs_u;
    wire [NCo*TrRsW-1:0]  tru_rs_d;
    wire [NCo-1:0]     rou_rq_v, rou_rq_r, rou_rq_l, rou_rs_v, rou_rs_r, rou_rs_l;
    wire [NCo*RoRqW-1:0]  rou_rq_d;
    wire [NCo*16-1:0]  rou_rq_u, rou_rs_u;
    wire [NCo*RoRsW-1:0]  rou_rs_d;
    if (CordicShared != 0) begin : g_cordic_pool
      pool_arbiter #(.Clients(NMax), .Units(CordicUnits), .InW(TrRqW), .OutW(TrRsW), .Depth(CoDepth)) u_translate_arbiter (
        .aclk(aclk), .aresetn(aresetn),
        .s_axis_req_tvalid(translate_rq_v), .s_axis_req_tready(translate_rq_r), .s_axis_req_tdata(translate_rq_d),
        .s_axis_req_tuser(translate_rq_u), .s_axis_req_tlast(translate_rq_l),
        .m_axis_req_tvalid(tru_rq_v), .m_axis_req_tready(tru_rq_r), .m_axis_req_tdata(tru_rq_d),
        .m_axis_req_tuser(tru_rq_u), .m_axis_req_tlast(tru_rq_l),
        .s_axis_res_tvalid(tru_rs_v), .s_axis_res_tready(tru_rs_r), .s_axis_res_tdata(tru_rs_d),
        .s_axis_res_tuser(tru_rs_u), .s_axis_res_tlast(tru_rs_l),
        .m_axis_res_tvalid(translate_rs_v), .m_axis_res_tready(translate_rs_r), .m_axis_res_tdata(translate_rs_d),
        .m_axis_res_tuser(translate_rs_u), .m_axis_res_tlast(translate_rs_l)
      );
      pool_arbiter #(.Clients(NMax), .Units(CordicUnits), .InW(RoRqW), .OutW(RoRsW), .Depth(CoDepth)) u_rotate_arbiter (
        .aclk(aclk), .aresetn(aresetn),
        .s_axis_req_tvalid(rotate_rq_v), .s_axis_req_tready(rotate_rq_r), .s_axis_req_tdata(rotate_rq_d),
        .s_axis_req_tuser(rotate_rq_u), .s_axis_req_tlast(rotate_rq_l),
        .m_axis_req_tvalid(rou_rq_v), .m_axis_req_tready(rou_rq_r), .m_axis_req_tdata(rou_rq_d),
        .m_axis_req_tuser(rou_rq_u), .m_axis_req_tlast(rou_rq_l),
        .s_axis_res_tvalid(rou_rs_v), .s_axis_res_tready(rou_rs_r), .s_axis_res_tdata(rou_rs_d),
        .s_axis_res_tuser(rou_rs_u), .s_axis_res_tlast(rou_rs_l),
        .m_axis_res_tvalid(rotate_rs_v), .m_axis_res_tready(rotate_rs_r), .m_axis_res_tdata(rotate_rs_d),
        .m_axis_res_tuser(rotate_rs_u), .m_axis_res_tlast(rotate_rs_l)
      );
    end else begin : g_cordic_private
      assign tru_rq_v = translate_rq_v;  assign translate_rq_r = tru_rq_r;  assign tru_rq_d = translate_rq_d;
      assign tru_rq_u = translate_rq_u;  assign tru_rq_l = translate_rq_l;
      assign translate_rs_v = tru_rs_v;  assign tru_rs_r = translate_rs_r;  assign translate_rs_d = tru_rs_d;
      assign translate_rs_u = tru_rs_u;  assign translate_rs_l = tru_rs_l;
      assign rou_rq_v = rotate_rq_v;  assign rotate_rq_r = rou_rq_r;  assign rou_rq_d = rotate_rq_d;
      assign rou_rq_u = rotate_rq_u;  assign rou_rq_l = rotate_rq_l;
      assign rotate_rs_v = rou_rs_v;  assign rou_rs_r = rotate_rs_r;  assign rotate_rs_d = rou_rs_d;
      assign rotate_rs_u = rou_rs_u;  assign rotate_rs_l = rou_rs_l;
    end
    for (k = 0; k < NCo; k = k + 1) begin : g_cordic
      // Translate: the cartesian channel only (the phase channel is unused).
      wire tr_phase_ready;
      cordic #(.Function(0), .Serial(CordicSerial), .RotationsPerStage(CordicRotationsPerStage)) u_translate (
        .aclk(aclk), .aresetn(aresetn),
        .s_axis_cartesian_tvalid(tru_rq_v[k]), .s_axis_cartesian_tready(tru_rq_r[k]),
        .s_axis_cartesian_tdata(tru_rq_d[k*TrRqW +: TrRqW]), .s_axis_cartesian_tuser(tru_rq_u[k*16 +: 16]),
        .s_axis_cartesian_tlast(tru_rq_l[k]),
        .s_axis_phase_tvalid(1'b0), .s_axis_phase_tready(tr_phase_ready), .s_axis_phase_tdata(16'd0),
        .m_axis_dout_tvalid(tru_rs_v[k]), .m_axis_dout_tready(tru_rs_r[k]),
        .m_axis_dout_tdata(tru_rs_d[k*TrRsW +: TrRsW]), .m_axis_dout_tuser(tru_rs_u[k*16 +: 16]),
        .m_axis_dout_tlast(tru_rs_l[k])
      );

      // Rotate: one beat is both input channels. The phase channel's TVALID
      // is held high, so the core starts the operation when the cartesian
      // TVALID shows it and the cartesian TREADY is the core's readiness
      // alone (the join's TREADY would otherwise depend on the beat's own
      // TVALID, which an arbiter's grant makes combinational). The phase
      // TDATA is read only at that edge.
      wire rot_phase_ready;
      cordic #(.Function(1), .Serial(CordicSerial), .RotationsPerStage(CordicRotationsPerStage)) u_rotate (
        .aclk(aclk), .aresetn(aresetn),
        .s_axis_cartesian_tvalid(rou_rq_v[k]), .s_axis_cartesian_tready(rou_rq_r[k]),
        .s_axis_cartesian_tdata(rou_rq_d[k*RoRqW +: CordicRotateCartesianW]), .s_axis_cartesian_tuser(rou_rq_u[k*16 +: 16]),
        .s_axis_cartesian_tlast(rou_rq_l[k]),
        .s_axis_phase_tvalid(1'b1), .s_axis_phase_tready(rot_phase_ready),
        .s_axis_phase_tdata(rou_rq_d[k*RoRqW + CordicRotateCartesianW +: CordicRotatePhaseW]),
        .m_axis_dout_tvalid(rou_rs_v[k]), .m_axis_dout_tready(rou_rs_r[k]),
        .m_axis_dout_tdata(rou_rs_d[k*RoRsW +: RoRsW]), .m_axis_dout_tuser(rou_rs_u[k*16 +: 16]),
        .m_axis_dout_tlast(rou_rs_l[k])
      );
      wire unused_ok = tr_phase_ready ^ rot_phase_ready;
    end
  endgenerate
endmodule

`default_nettype wire
