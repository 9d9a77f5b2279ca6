// The whole accelerator in Verilog for the per-robot architectures: the
// scheduler (rtl/src/scheduler.v, with its NMAX robot controllers) wired
// straight to every robot's private units, no TLM in between
// (docs/rtl_control.md, docs/interfaces.md). Per robot r:
//   - 1 update_unit (UmPipelined: 0 iterative 8/8, 1 pipelined 4/1);
//   - CdUnits collision_units (CdPipelined: 0 iterative 10/10, 1 pipelined
//     6/1) behind unit_dispatch, which grants each of the controller's CD
//     beats to the unit the TLM arbiter would pick at that edge (fewest in
//     flight, lowest index) and returns the results in request order;
//   - 1 velocity_selector (with its own CORDIC cores);
//   - 1 cordic translate (Function 0) and 1 cordic rotate (Function 1) for
//     the controller's translate / rotate channels; a rotate beat is x, y
//     (TDATA[31:0], the cartesian channel) and phase (TDATA[47:32]), driven
//     together (both channels' TVALID, handshake when both are ready).
// The CORDIC cores run the default CordicParams (16 iterations, 13 guard
// bits, coarse rotation, gain compensation); CordicSerial picks parallel (0)
// or word-serial (1) for all of them, the selector's included.
// This is the TLM architecture thesis_parallel (UmPipelined 0, CdPipelined 0,
// CdUnits n-1, CordicSerial 0) when NMAX = n robots run a step.
// Ports: the scheduler's step and commands channels. Reset: synchronous,
// active low, everything.
module accelerator #(
  parameter integer NMAX            = 8,
  parameter integer Policy          = 1,        // 0 thesis, 1 rvo
  parameter integer T               = 26,       // [1]
  parameter [31:0]  R2              = 32'd429496,   // [0x318FC]
  parameter [31:0]  NearR2          = 32'd4194304,
  parameter integer FreeStepsK      = 8,
  parameter integer MaxIterations   = 80,
  parameter integer RightHandRule   = 1,        // [0]
  parameter integer VMax            = 819,
  parameter integer GainQ8_8        = 256,
  parameter integer Bias            = 2860,
  parameter integer RvoTable        = 65,
  parameter integer Tolerance       = 102,
  parameter integer SchedulerCycles = 2,
  // The units.
  parameter integer UmPipelined     = 0,
  parameter integer TFracBits       = 8,        // UM t fraction bits: rvo 8 [0]
  parameter integer CdPipelined     = 0,
  parameter integer CdUnits         = (NMAX > 1) ? NMAX - 1 : 1,  // per robot, >= 1
  parameter integer TauQ8_8         = 1024,     // CD rvo horizon
  parameter integer CordicSerial    = 0
) (
  input  wire                 aclk,
  input  wire                 aresetn,  // synchronous, active low

  input  wire                 s_axis_step_tvalid,
  output wire                 s_axis_step_tready,
  input  wire [NMAX*144-1:0]  s_axis_step_tdata,
  input  wire [15:0]          s_axis_step_tuser,
  input  wire                 s_axis_step_tlast,

  output wire                 m_axis_commands_tvalid,
  input  wire                 m_axis_commands_tready,
  output wire [NMAX*80-1:0]   m_axis_commands_tdata,
  output wire [15:0]          m_axis_commands_tuser,
  output wire                 m_axis_commands_tlast
);
  generate
    if (CdUnits < 1 || CdUnits > 255) begin : g_bad_cd_units
      $error("accelerator: CdUnits must lie in 1..255");
    end
  endgenerate

  // Controller r's channels (slices as in scheduler.v).
  wire [NMAX-1:0]      um_rq_v, um_rq_r, um_rq_l, um_rs_v, um_rs_r, um_rs_l;
  wire [NMAX*112-1:0] um_rq_d;
  wire [NMAX*16-1:0]  um_rq_u, um_rs_u;
  wire [NMAX*72-1:0] um_rs_d;
  wire [NMAX-1:0]      cd_rq_v, cd_rq_r, cd_rq_l, cd_rs_v, cd_rs_r, cd_rs_l;
  wire [NMAX*160-1:0] cd_rq_d;
  wire [NMAX*16-1:0]  cd_rq_u, cd_rs_u;
  wire [NMAX*344-1:0] cd_rs_d;
  wire [NMAX-1:0]      vs_rq_v, vs_rq_r, vs_rq_l, vs_rs_v, vs_rs_r, vs_rs_l;
  wire [NMAX*80-1:0] vs_rq_d;
  wire [NMAX*16-1:0]  vs_rq_u, vs_rs_u;
  wire [NMAX*40-1:0] vs_rs_d;
  wire [NMAX-1:0]      translate_rq_v, translate_rq_r, translate_rq_l, translate_rs_v, translate_rs_r, translate_rs_l;
  wire [NMAX*32-1:0] translate_rq_d;
  wire [NMAX*16-1:0]  translate_rq_u, translate_rs_u;
  wire [NMAX*40-1:0] translate_rs_d;
  wire [NMAX-1:0]      rotate_rq_v, rotate_rq_r, rotate_rq_l, rotate_rs_v, rotate_rs_r, rotate_rs_l;
  wire [NMAX*48-1:0] rotate_rq_d;
  wire [NMAX*16-1:0]  rotate_rq_u, rotate_rs_u;
  wire [NMAX*40-1:0] rotate_rs_d;

  scheduler #(
    .NMAX(NMAX), .Policy(Policy), .T(T), .R2(R2), .NearR2(NearR2), .FreeStepsK(FreeStepsK),
    .MaxIterations(MaxIterations), .RightHandRule(RightHandRule), .VMax(VMax), .GainQ8_8(GainQ8_8),
    .Bias(Bias), .RvoTable(RvoTable), .Tolerance(Tolerance), .SchedulerCycles(SchedulerCycles)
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

  genvar r;
  generate
    for (r = 0; r < NMAX; r = r + 1) begin : g_robot
      update_unit #(.Pipelined(UmPipelined), .TFracBits(TFracBits)) u_um (
        .aclk(aclk), .aresetn(aresetn),
        .s_axis_state_tvalid(um_rq_v[r]), .s_axis_state_tready(um_rq_r[r]),
        .s_axis_state_tdata(um_rq_d[r*112 +: 112]), .s_axis_state_tuser(um_rq_u[r*16 +: 16]),
        .s_axis_state_tlast(um_rq_l[r]),
        .m_axis_prediction_tvalid(um_rs_v[r]), .m_axis_prediction_tready(um_rs_r[r]),
        .m_axis_prediction_tdata(um_rs_d[r*72 +: 72]), .m_axis_prediction_tuser(um_rs_u[r*16 +: 16]),
        .m_axis_prediction_tlast(um_rs_l[r])
      );

      // Collision units behind the dispatcher.
      wire [CdUnits-1:0]     u_rq_v, u_rq_r, u_rq_l, u_rs_v, u_rs_r, u_rs_l;
      wire [CdUnits*160-1:0] u_rq_d;
      wire [CdUnits*16-1:0]  u_rq_u, u_rs_u;
      wire [CdUnits*344-1:0] u_rs_d;
      unit_dispatch #(.Units(CdUnits), .InW(160), .OutW(344), .Depth((NMAX > 1) ? NMAX - 1 : 1)) u_cd_dispatch (
        .aclk(aclk), .aresetn(aresetn),
        .s_axis_req_tvalid(cd_rq_v[r]), .s_axis_req_tready(cd_rq_r[r]),
        .s_axis_req_tdata(cd_rq_d[r*160 +: 160]), .s_axis_req_tuser(cd_rq_u[r*16 +: 16]),
        .s_axis_req_tlast(cd_rq_l[r]),
        .m_axis_req_tvalid(u_rq_v), .m_axis_req_tready(u_rq_r), .m_axis_req_tdata(u_rq_d),
        .m_axis_req_tuser(u_rq_u), .m_axis_req_tlast(u_rq_l),
        .s_axis_res_tvalid(u_rs_v), .s_axis_res_tready(u_rs_r), .s_axis_res_tdata(u_rs_d),
        .s_axis_res_tuser(u_rs_u), .s_axis_res_tlast(u_rs_l),
        .m_axis_res_tvalid(cd_rs_v[r]), .m_axis_res_tready(cd_rs_r[r]),
        .m_axis_res_tdata(cd_rs_d[r*344 +: 344]), .m_axis_res_tuser(cd_rs_u[r*16 +: 16]),
        .m_axis_res_tlast(cd_rs_l[r])
      );
      genvar c;
      for (c = 0; c < CdUnits; c = c + 1) begin : g_cd
        collision_unit #(.Pipelined(CdPipelined), .Policy(Policy), .TauQ8_8(TauQ8_8)) u_cd (
          .aclk(aclk), .aresetn(aresetn),
          .s_axis_pair_tvalid(u_rq_v[c]), .s_axis_pair_tready(u_rq_r[c]),
          .s_axis_pair_tdata(u_rq_d[c*160 +: 160]), .s_axis_pair_tuser(u_rq_u[c*16 +: 16]),
          .s_axis_pair_tlast(u_rq_l[c]),
          .m_axis_result_tvalid(u_rs_v[c]), .m_axis_result_tready(u_rs_r[c]),
          .m_axis_result_tdata(u_rs_d[c*344 +: 344]), .m_axis_result_tuser(u_rs_u[c*16 +: 16]),
          .m_axis_result_tlast(u_rs_l[c])
        );
      end

      velocity_selector #(.Policy(Policy), .Serial(CordicSerial)) u_vs (
        .aclk(aclk), .aresetn(aresetn),
        .s_axis_candidate_tvalid(vs_rq_v[r]), .s_axis_candidate_tready(vs_rq_r[r]),
        .s_axis_candidate_tdata(vs_rq_d[r*80 +: 80]), .s_axis_candidate_tuser(vs_rq_u[r*16 +: 16]),
        .s_axis_candidate_tlast(vs_rq_l[r]),
        .m_axis_velocity_tvalid(vs_rs_v[r]), .m_axis_velocity_tready(vs_rs_r[r]),
        .m_axis_velocity_tdata(vs_rs_d[r*40 +: 40]), .m_axis_velocity_tuser(vs_rs_u[r*16 +: 16]),
        .m_axis_velocity_tlast(vs_rs_l[r])
      );

      // Translate: the cartesian channel only (the phase channel is unused).
      wire tr_phase_ready;
      cordic #(.Function(0), .Serial(CordicSerial)) u_translate (
        .aclk(aclk), .aresetn(aresetn),
        .s_axis_cartesian_tvalid(translate_rq_v[r]), .s_axis_cartesian_tready(translate_rq_r[r]),
        .s_axis_cartesian_tdata(translate_rq_d[r*32 +: 32]), .s_axis_cartesian_tuser(translate_rq_u[r*16 +: 16]),
        .s_axis_cartesian_tlast(translate_rq_l[r]),
        .s_axis_phase_tvalid(1'b0), .s_axis_phase_tready(tr_phase_ready), .s_axis_phase_tdata(16'd0),
        .m_axis_dout_tvalid(translate_rs_v[r]), .m_axis_dout_tready(translate_rs_r[r]),
        .m_axis_dout_tdata(translate_rs_d[r*40 +: 40]), .m_axis_dout_tuser(translate_rs_u[r*16 +: 16]),
        .m_axis_dout_tlast(translate_rs_l[r])
      );

      // Rotate: one controller beat drives both input channels together; it
      // is taken when both are ready (the core joins them at one edge).
      wire rot_cart_ready;
      wire rot_phase_ready;
      wire rot_valid = rotate_rq_v[r];
      assign rotate_rq_r[r] = rot_cart_ready & rot_phase_ready;
      cordic #(.Function(1), .Serial(CordicSerial)) u_rotate (
        .aclk(aclk), .aresetn(aresetn),
        .s_axis_cartesian_tvalid(rot_valid), .s_axis_cartesian_tready(rot_cart_ready),
        .s_axis_cartesian_tdata(rotate_rq_d[r*48 +: 32]), .s_axis_cartesian_tuser(rotate_rq_u[r*16 +: 16]),
        .s_axis_cartesian_tlast(rotate_rq_l[r]),
        .s_axis_phase_tvalid(rot_valid), .s_axis_phase_tready(rot_phase_ready),
        .s_axis_phase_tdata(rotate_rq_d[r*48 + 32 +: 16]),
        .m_axis_dout_tvalid(rotate_rs_v[r]), .m_axis_dout_tready(rotate_rs_r[r]),
        .m_axis_dout_tdata(rotate_rs_d[r*40 +: 40]), .m_axis_dout_tuser(rotate_rs_u[r*16 +: 16]),
        .m_axis_dout_tlast(rotate_rs_l[r])
      );
      wire unused_ok = tr_phase_ready;
    end
  endgenerate
endmodule
