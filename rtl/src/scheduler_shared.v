// Scheduler with shared controllers and a state memory (the TLM's
// architecture keys "controllers": C, "state_read_cycles": ReadCycles,
// "controller_dispatch": "interleaved"; TLM twin tlm/system/scheduler.* and
// tlm/system/robot_controller.cpp run_shared). Up to 1024 robots: the step
// comes as one beat per robot and the commands leave as one beat per robot,
// so no port grows with NMax; C robot_controller instances (Shared = 1),
// controller c serving robots c, c + C, ... below n_robots. The units are
// outside, as for rtl/src/scheduler.v: controller c's five channel pairs are
// ports, flattened, its slice at [c*W +: W]. docs/rtl_scheduler_shared.md.
//
// Formats (byte 0 = TDATA[7:0], fields little-endian, tlm/system/step_payload.hpp):
//   s_axis_step: one beat per robot, in robot order: TDATA[143:0] its 18 state
//     bytes x y vx vy ax ay tx ty (int16, Q5.11) free_steps (uint16); TUSER
//     n_robots (read on the last beat); TLAST on the last beat.
//   m_axis_commands: one beat per robot, in robot order: TDATA[79:0] its 10
//     command bytes vx vy (Q5.11) iterations free_steps (uint16) flags
//     (uint8) reserved; TUSER the number of predictions that overflowed;
//     TLAST on the last beat.
//
// Memories (each a registered read; rtl/src/robot_controller.v reads a
// burst's first word ReadCycles edges after naming it):
//   states: NMax x 144 bits, written as the beats come, one copy per
//     controller (its read port);
//   reached: NMax flags from one target checker on the beat stream (two
//     cycles behind the beats), read beside the state with the write
//     forwarded (the last robot's flag is written as the controllers start);
//   predictions: bank w holds controller w's robots (entry k = its k-th
//     robot), written in result order; every controller reads every bank at
//     entry j / C and takes bank j mod C (C x C banks of ceil(NMax / C) x 64
//     bits; C a power of two makes the split wiring);
//   commands: bank w holds controller w's commands the same way, read by the
//     commands stream (the write forwarded, so that the first beat shows
//     with the last command).
//
// Timing (cycles of aclk; the TLM's step latency counts from A):
//   the step's beats   one per edge while idle (TREADY high exactly then);
//   edge A             the last beat (TLAST); the controllers sample start at
//                      A + 2 (as one target checker per robot);
//   then               docs/rtl_robot_controller.md "Shared": each read burst
//                      waits ReadCycles edges; all_predicted = AND of the
//                      pred_done of the controllers that have robots;
//   edge H             the last controller's last command is decided: the
//                      first commands beat is valid from just after H, the
//                      others follow one per handshake; idle again after the
//                      last beat's handshake.
// Refused step: n_robots 0 or above NMax, or a beat count other than
// n_robots, is answered with one commands beat, TDATA 0, TUSER 16'hFFFF,
// TLAST 1 (the TLM scheduler answers a mis-sized step with an error).
//
// Reset: synchronous, active low; clears the FSM, the counters and every
// controller. The memories are not reset: each word is written before a
// step reads it.
`default_nettype none
`include "mrca_axis_widths.vh"

module scheduler_shared #(
  parameter integer NMax            = 16,       // robots, 1..1024
  parameter integer Controllers     = 4,        // C, 1..NMax
  parameter integer ReadCycles      = 1,        // edges from a burst's first address to its word, 1..64
  parameter integer Policy          = 1,        // 0 thesis, 1 rvo
  // The controller's parameters, passed through (scheduler.v's defaults).
  parameter integer T               = 26,
  parameter [31:0]  R2              = 32'd429496,
  parameter [31:0]  R2Reached       = 32'd352741,
  parameter [31:0]  R2Level0        = 32'd241592,   // rvo: at most these against a slower candidate (robot_controller.v)
  parameter [31:0]  R2Level1        = 32'd251761,
  parameter [31:0]  R2Level2        = 32'd305765,
  parameter [31:0]  R2Level3        = 32'd365009,
  parameter [31:0]  NearR2          = 32'd4194304,
  parameter integer FreeStepsK      = 8,
  parameter integer MaxIterations   = 80,
  parameter integer RightHandRule   = 1,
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
  parameter integer Tolerance       = 102,      // Q5.11 m, target checker (5 cm)
  // Neighbour selection, as scheduler.v's (golden NeighbourSelectParams; off: every robot).
  parameter integer NbrSelect        = 0,       // 1: candidates against the k nearest only (NMax >= 2)
  parameter integer NbrMaxNeighbours = 8,       // k, 1..8
  parameter integer NbrRadius        = 0,       // Q5.11 m, 0..32767
  parameter integer NbrRadiusNone    = 1,       // 1: no radius limit
  parameter integer NbrLanes         = 1,       // the block's distance lanes, 1..64 (at most NMax)
  parameter integer NbrGridBits      = 0,       // 0: all pairs; 1..6: the block's spatial grid (Lanes 1)
  // Dispatch after the barrier: 0 interleaved (robot r on controller r mod
  // C), 1 next_free (a free controller claims, the grant comes the edge
  // after: the robots in order, lowest controller first among one edge's
  // claims).
  parameter integer NextFree         = 0
) (
  input  wire                 aclk,
  input  wire                 aresetn,  // synchronous, active low

  input  wire                 s_axis_step_tvalid,
  output wire                 s_axis_step_tready,
  input  wire [143:0]         s_axis_step_tdata,
  input  wire [15:0]          s_axis_step_tuser,
  input  wire                 s_axis_step_tlast,

  output wire                 m_axis_commands_tvalid,
  input  wire                 m_axis_commands_tready,
  output wire [79:0]          m_axis_commands_tdata,
  output wire [15:0]          m_axis_commands_tuser,
  output wire                 m_axis_commands_tlast,

  // Controller c's unit channels (its slice of each).
  output wire [Controllers-1:0] m_axis_um_tvalid,
  input  wire [Controllers-1:0] m_axis_um_tready,
  output wire [Controllers*`MRCA_UPDATE_UNIT_STATE_W-1:0] m_axis_um_tdata,
  output wire [Controllers*16-1:0]   m_axis_um_tuser,
  output wire [Controllers-1:0] m_axis_um_tlast,
  input  wire [Controllers-1:0] s_axis_um_tvalid,
  output wire [Controllers-1:0] s_axis_um_tready,
  input  wire [Controllers*`MRCA_UPDATE_UNIT_PREDICTION_W-1:0] s_axis_um_tdata,
  input  wire [Controllers*16-1:0]   s_axis_um_tuser,
  input  wire [Controllers-1:0] s_axis_um_tlast,

  output wire [Controllers-1:0] m_axis_cd_tvalid,
  input  wire [Controllers-1:0] m_axis_cd_tready,
  output wire [Controllers*`MRCA_COLLISION_UNIT_PAIR_W-1:0] m_axis_cd_tdata,
  output wire [Controllers*16-1:0]   m_axis_cd_tuser,
  output wire [Controllers-1:0] m_axis_cd_tlast,
  input  wire [Controllers-1:0] s_axis_cd_tvalid,
  output wire [Controllers-1:0] s_axis_cd_tready,
  input  wire [Controllers*`MRCA_COLLISION_UNIT_RESULT_W-1:0] s_axis_cd_tdata,
  input  wire [Controllers*16-1:0]   s_axis_cd_tuser,
  input  wire [Controllers-1:0] s_axis_cd_tlast,

  output wire [Controllers-1:0] m_axis_vs_tvalid,
  input  wire [Controllers-1:0] m_axis_vs_tready,
  output wire [Controllers*`MRCA_VELOCITY_SELECTOR_CANDIDATE_W-1:0] m_axis_vs_tdata,
  output wire [Controllers*16-1:0]   m_axis_vs_tuser,
  output wire [Controllers-1:0] m_axis_vs_tlast,
  input  wire [Controllers-1:0] s_axis_vs_tvalid,
  output wire [Controllers-1:0] s_axis_vs_tready,
  input  wire [Controllers*`MRCA_VELOCITY_SELECTOR_VELOCITY_W-1:0] s_axis_vs_tdata,
  input  wire [Controllers*16-1:0]   s_axis_vs_tuser,
  input  wire [Controllers-1:0] s_axis_vs_tlast,

  output wire [Controllers-1:0] m_axis_translate_tvalid,
  input  wire [Controllers-1:0] m_axis_translate_tready,
  output wire [Controllers*`MRCA_CORDIC_TRANSLATE_REQUEST_W-1:0] m_axis_translate_tdata,
  output wire [Controllers*16-1:0]   m_axis_translate_tuser,
  output wire [Controllers-1:0] m_axis_translate_tlast,
  input  wire [Controllers-1:0] s_axis_translate_tvalid,
  output wire [Controllers-1:0] s_axis_translate_tready,
  input  wire [Controllers*`MRCA_CORDIC_TRANSLATE_RESPONSE_W-1:0] s_axis_translate_tdata,
  input  wire [Controllers*16-1:0]   s_axis_translate_tuser,
  input  wire [Controllers-1:0] s_axis_translate_tlast,

  output wire [Controllers-1:0] m_axis_rotate_tvalid,
  input  wire [Controllers-1:0] m_axis_rotate_tready,
  output wire [Controllers*`MRCA_CORDIC_ROTATE_REQUEST_W-1:0] m_axis_rotate_tdata,
  output wire [Controllers*16-1:0]   m_axis_rotate_tuser,
  output wire [Controllers-1:0] m_axis_rotate_tlast,
  input  wire [Controllers-1:0] s_axis_rotate_tvalid,
  output wire [Controllers-1:0] s_axis_rotate_tready,
  input  wire [Controllers*`MRCA_CORDIC_ROTATE_RESPONSE_W-1:0] s_axis_rotate_tdata,
  input  wire [Controllers*16-1:0]   s_axis_rotate_tuser,
  input  wire [Controllers-1:0] s_axis_rotate_tlast
);

`include "mrca_axis_fields.vh"

  generate
    if (NMax < 1 || NMax > 1024 || Controllers < 1 || Controllers > NMax || ReadCycles < 1 ||
        ReadCycles > 64 || (NbrSelect != 0 && NMax < 2) || (NextFree != 0 && NextFree != 1)) begin : g_bad_shape
      initial begin
        $display("%%Error: scheduler_shared: need 1 <= NMax <= 1024 (2 with NbrSelect), 1 <= Controllers <= NMax, 1 <= ReadCycles <= 64");
        $finish;
      end
    end
  endgenerate

  localparam integer C     = Controllers;
  localparam integer E     = (NMax + C - 1) / C;         // prediction bank entries
  localparam integer EC    = (NextFree != 0) ? NMax : E;  // command bank entries (next_free: by robot)
  localparam integer AW    = (NMax > 1) ? $clog2(NMax) : 1;
  localparam integer EW    = (E > 1) ? $clog2(E) : 1;
  localparam integer ECW   = (EC > 1) ? $clog2(EC) : 1;
  localparam integer ECP   = 1 << ECW;                     // entries an ECW-bit index reaches
  localparam integer BW    = (C > 1) ? $clog2(C) : 1;
  localparam [31:0]  NMax32 = NMax;
  localparam [31:0]  C32    = C;
  localparam [31:0]  E32    = E;

  // --- FSM -------------------------------------------------------------------
  localparam [2:0] S_LOAD   = 3'd0,  // taking the step's beats (TREADY high)
                   S_CHECK  = 3'd1,  // A .. A+1: the last beat's flag on its way
                   S_START  = 3'd2,  // A+1 .. A+2: start registered, flags not yet cleared
                   S_RUN    = 3'd3,  // the controllers run
                   S_OUT    = 3'd4,  // the commands stream (its first beat shows in S_RUN)
                   S_REFUSE = 3'd5,  // the refusal beat
                   S_NBR    = 3'd6;  // NbrSelect: waiting for the last neighbour list

  reg  [2:0]  state_q;
  reg  [15:0] k_q;        // beats taken in this step
  reg  [15:0] n_q;        // n_robots of the running step
  reg  [15:0] ovf_q;      // overflowed predictions
  reg  [15:0] out_q;      // robot of the commands beat shown
  reg  [BW-1:0] ob_q;     // ... its bank (out_q mod C)
  reg  [ECW-1:0] oe_q;    // ... its entry (out_q / C; next_free: out_q)
  reg         start_q;
  wire        start;     // the controllers' start: start_q, or the edge that takes the last list
  wire        nbr_done;  // NbrSelect: the last list is taken at this edge

  wire step_hs = s_axis_step_tvalid & s_axis_step_tready;
  wire cmd_hs  = m_axis_commands_tvalid & m_axis_commands_tready;
  wire [15:0] beats = k_q + 16'd1;  // with this beat
  wire refuse = (s_axis_step_tuser == 16'd0) || (s_axis_step_tuser > NMax32[15:0]) ||
                (beats != s_axis_step_tuser);
  wire last_in = step_hs & s_axis_step_tlast;

  // --- states and the target checker -------------------------------------------
  // The beat's word is written at its edge; its flag two edges later (the
  // checker's squares are registered, its compare is not).
  wire wr_state = step_hs && (k_q < NMax32[15:0]);
  wire [AW-1:0] wr_addr = k_q[AW-1:0];
  reg           p0_v_q, p1_v_q;
  reg  [143:0]  p0_state_q;
  reg  [AW-1:0] p0_addr_q, p1_addr_q;
  wire          hit;
  scheduler_target_check #(.Tolerance(Tolerance)) u_check (
    .aclk(aclk), .en(p0_v_q), .state(p0_state_q), .reached(hit));
  reg  [NMax-1:0] reached_q;
  wire          flag_we = p1_v_q;

  always @(posedge aclk) begin
    if (!aresetn) begin
      p0_v_q <= 1'b0;
      p1_v_q <= 1'b0;
    end else begin
      p0_v_q <= wr_state;
      p1_v_q <= p0_v_q;
    end
    p0_state_q <= s_axis_step_tdata;
    p0_addr_q  <= wr_addr;
    p1_addr_q  <= p0_addr_q;
    if (flag_we) reached_q[p1_addr_q] <= hit;
  end

  // --- the controllers and their read ports ----------------------------------------
  wire [C-1:0]    pred_done, cmd_valid, pred_we, pred_wovf, cmd_we;
  wire [C*16-1:0] rd_addr, pred_robot, cmd_robot;
  wire [C*64-1:0] pred_wdata;
  wire [C*80-1:0] cmd_wdata, cmd_unused;
  wire [C*64-1:0] pred_unused;
  wire [C-1:0]    pred_ovf_unused;
  wire [C*144-1:0] rd_state;
  wire [C*64-1:0]  rd_pred;
  wire [C-1:0]     rd_reached;
  wire [C*144-1:0] rd_nbrs;
  // NbrSelect: the list being written (robot list_robot's, ids increasing).
  wire             list_we;
  wire [AW-1:0]    list_robot;
  wire [143:0]     list_word;
  // Controllers that have robots this step; the others count as done.
  wire [C-1:0]     busy;
  // Each writer's next bank entry (its k-th prediction, its k-th command).
  reg  [C*EW-1:0]  pk_q;
  reg  [C*ECW-1:0] ck_q;
  // next_free: the claims, each claimant's grant, the next robot to grant.
  wire [C-1:0]     claim;
  wire [C*16-1:0]  grant;
  reg  [15:0]      next_q;

  wire all_predicted = (state_q == S_RUN) & (&(pred_done | ~busy));
  wire all_commanded = (state_q == S_RUN) & (&(cmd_valid | ~busy));

  genvar c, w;
  generate
    for (c = 0; c < C; c = c + 1) begin : g_ctrl
      localparam [31:0] Slot32 = c;
      assign busy[c] = n_q > Slot32[15:0];

      // The read port: the robot's state copy, its flag (the write
      // forwarded) and its prediction (every bank at entry j / C, then bank
      // j mod C).
      wire [15:0]   a16  = rd_addr[c*16 +: 16];
      wire [AW-1:0] a    = (a16 < NMax32[15:0]) ? a16[AW-1:0] : {AW{1'b0}};
      wire [31:0]   a32  = {{(32-AW){1'b0}}, a};
      wire [31:0]   ae32 = a32 / C32;
      wire [31:0]   ab32 = a32 % C32;
      reg  [143:0]  mem_state [0:NMax-1];
      reg  [143:0]  st_q;
      reg           re_q;
      reg  [BW-1:0] bank_q;
      always @(posedge aclk) begin
        if (wr_state) mem_state[wr_addr] <= s_axis_step_tdata;
        st_q   <= mem_state[a];
        re_q   <= (flag_we && p1_addr_q == a) ? hit : reached_q[a];
        bank_q <= ab32[BW-1:0];
      end
      assign rd_state[c*144 +: 144] = st_q;
      assign rd_reached[c] = re_q;

      wire [C*64-1:0] bank_words;
      for (w = 0; w < C; w = w + 1) begin : g_bank
        reg [63:0] mem_pred [0:E-1];
        reg [63:0] word_q;
        always @(posedge aclk) begin
          if (pred_we[w]) mem_pred[pk_q[w*EW +: EW]] <= pred_wdata[w*64 +: 64];
          word_q <= mem_pred[ae32[EW-1:0]];
        end
        assign bank_words[w*64 +: 64] = word_q;
      end
      assign rd_pred[c*64 +: 64] = bank_words[bank_q*64 +: 64];

      // The robot's neighbour list (read only after the last list is in).
      if (NbrSelect != 0) begin : g_list
        reg [143:0] mem_nbr [0:NMax-1];
        reg [143:0] nb_q;
        always @(posedge aclk) begin
          if (list_we) mem_nbr[list_robot] <= list_word;
          nb_q <= mem_nbr[a];
        end
        assign rd_nbrs[c*144 +: 144] = nb_q;
      end else begin : g_no_list
        assign rd_nbrs[c*144 +: 144] = 144'd0;
      end
      wire unused_addr = ^{ae32[31:EW], ab32[31:BW], a16};

      robot_controller #(
        .NMax         (NMax),
        .Index        (c),
        .Policy       (Policy),
        .T            (T),
        .R2           (R2),
        .R2Reached    (R2Reached),
        .R2Level0     (R2Level0),
        .R2Level1     (R2Level1),
        .R2Level2     (R2Level2),
        .R2Level3     (R2Level3),
        .NearR2       (NearR2),
        .FreeStepsK   (FreeStepsK),
        .MaxIterations(MaxIterations),
        .RightHandRule(RightHandRule),
        .VMax         (VMax),
        .GainQ8_8     (GainQ8_8),
        .Bias         (Bias),
        .WaitSteps    (WaitSteps),
        .DetourSteps  (DetourSteps),
        .DetourBias   (DetourBias),
        .MakeWay      (MakeWay),
        .MakeWayReachR2(MakeWayReachR2),
        .MakeWayLineR2(MakeWayLineR2),
        .MakeWayOffset(MakeWayOffset),
        .RvoTable     (RvoTable),
        .Select       (NbrSelect),
        .Overlap      (0),
        .Shared       (1),
        .Controllers  (C),
        .ReadCycles   (ReadCycles),
        .NextFree     (NextFree)
      ) u_ctrl (
        .aclk         (aclk),
        .aresetn      (aresetn),
        .n_robots     (n_q),
        .start        (start),
        // The wired buses are unused (Shared = 1); wide zeros at large NMax.
        /* verilator lint_off WIDTHCONCAT */
        .states       ({(NMax*144){1'b0}}),
        .reached      ({NMax{1'b0}}),
        .predicted    ({(NMax*64){1'b0}}),
        /* verilator lint_on WIDTHCONCAT */
        .all_predicted(all_predicted),
        .neighbours   ({NMax{1'b0}}),
        .pred_done    (pred_done[c]),
        .pred         (pred_unused[c*64 +: 64]),
        .pred_overflow(pred_ovf_unused[c]),
        .cmd_valid    (cmd_valid[c]),
        .cmd          (cmd_unused[c*80 +: 80]),
        .rd_addr      (rd_addr[c*16 +: 16]),
        .rd_state     (rd_state[c*144 +: 144]),
        .rd_reached   (rd_reached[c]),
        .rd_pred      (rd_pred[c*64 +: 64]),
        .rd_nbrs      (rd_nbrs[c*144 +: 144]),
        .pred_we      (pred_we[c]),
        .pred_robot   (pred_robot[c*16 +: 16]),
        .pred_wdata   (pred_wdata[c*64 +: 64]),
        .pred_wovf    (pred_wovf[c]),
        .cmd_we       (cmd_we[c]),
        .cmd_robot    (cmd_robot[c*16 +: 16]),
        .cmd_wdata    (cmd_wdata[c*80 +: 80]),
        .claim        (claim[c]),
        .grant_robot  (grant[c*16 +: 16]),

        .m_axis_um_tvalid(m_axis_um_tvalid[c]),
        .m_axis_um_tready(m_axis_um_tready[c]),
        .m_axis_um_tdata (m_axis_um_tdata[c*UpdateUnitStateW +: UpdateUnitStateW]),
        .m_axis_um_tuser (m_axis_um_tuser[c*16 +: 16]),
        .m_axis_um_tlast (m_axis_um_tlast[c]),
        .s_axis_um_tvalid(s_axis_um_tvalid[c]),
        .s_axis_um_tready(s_axis_um_tready[c]),
        .s_axis_um_tdata (s_axis_um_tdata[c*UpdateUnitPredictionW +: UpdateUnitPredictionW]),
        .s_axis_um_tuser (s_axis_um_tuser[c*16 +: 16]),
        .s_axis_um_tlast (s_axis_um_tlast[c]),

        .m_axis_cd_tvalid(m_axis_cd_tvalid[c]),
        .m_axis_cd_tready(m_axis_cd_tready[c]),
        .m_axis_cd_tdata (m_axis_cd_tdata[c*CollisionUnitPairW +: CollisionUnitPairW]),
        .m_axis_cd_tuser (m_axis_cd_tuser[c*16 +: 16]),
        .m_axis_cd_tlast (m_axis_cd_tlast[c]),
        .s_axis_cd_tvalid(s_axis_cd_tvalid[c]),
        .s_axis_cd_tready(s_axis_cd_tready[c]),
        .s_axis_cd_tdata (s_axis_cd_tdata[c*CollisionUnitResultW +: CollisionUnitResultW]),
        .s_axis_cd_tuser (s_axis_cd_tuser[c*16 +: 16]),
        .s_axis_cd_tlast (s_axis_cd_tlast[c]),

        .m_axis_vs_tvalid(m_axis_vs_tvalid[c]),
        .m_axis_vs_tready(m_axis_vs_tready[c]),
        .m_axis_vs_tdata (m_axis_vs_tdata[c*VelocitySelectorCandidateW +: VelocitySelectorCandidateW]),
        .m_axis_vs_tuser (m_axis_vs_tuser[c*16 +: 16]),
        .m_axis_vs_tlast (m_axis_vs_tlast[c]),
        .s_axis_vs_tvalid(s_axis_vs_tvalid[c]),
        .s_axis_vs_tready(s_axis_vs_tready[c]),
        .s_axis_vs_tdata (s_axis_vs_tdata[c*VelocitySelectorVelocityW +: VelocitySelectorVelocityW]),
        .s_axis_vs_tuser (s_axis_vs_tuser[c*16 +: 16]),
        .s_axis_vs_tlast (s_axis_vs_tlast[c]),

        .m_axis_translate_tvalid(m_axis_translate_tvalid[c]),
        .m_axis_translate_tready(m_axis_translate_tready[c]),
        .m_axis_translate_tdata (m_axis_translate_tdata[c*CordicTranslateRequestW +: CordicTranslateRequestW]),
        .m_axis_translate_tuser (m_axis_translate_tuser[c*16 +: 16]),
        .m_axis_translate_tlast (m_axis_translate_tlast[c]),
        .s_axis_translate_tvalid(s_axis_translate_tvalid[c]),
        .s_axis_translate_tready(s_axis_translate_tready[c]),
        .s_axis_translate_tdata (s_axis_translate_tdata[c*CordicTranslateResponseW +: CordicTranslateResponseW]),
        .s_axis_translate_tuser (s_axis_translate_tuser[c*16 +: 16]),
        .s_axis_translate_tlast (s_axis_translate_tlast[c]),

        .m_axis_rotate_tvalid(m_axis_rotate_tvalid[c]),
        .m_axis_rotate_tready(m_axis_rotate_tready[c]),
        .m_axis_rotate_tdata (m_axis_rotate_tdata[c*CordicRotateRequestW +: CordicRotateRequestW]),
        .m_axis_rotate_tuser (m_axis_rotate_tuser[c*16 +: 16]),
        .m_axis_rotate_tlast (m_axis_rotate_tlast[c]),
        .s_axis_rotate_tvalid(s_axis_rotate_tvalid[c]),
        .s_axis_rotate_tready(s_axis_rotate_tready[c]),
        .s_axis_rotate_tdata (s_axis_rotate_tdata[c*CordicRotateResponseW +: CordicRotateResponseW]),
        .s_axis_rotate_tuser (s_axis_rotate_tuser[c*16 +: 16]),
        .s_axis_rotate_tlast (s_axis_rotate_tlast[c])
      );
    end
  endgenerate

  // --- neighbour selection ---------------------------------------------------------
  // From the edge after A the positions stream into neighbour_select, one
  // beat per robot and clock, from a copy of the states (the write
  // forwarded: with one robot its beat is written at A); each list is
  // stored with its ids in increasing order (the order the golden controller
  // checks its neighbours in), ids past count 16'hFFFF. The controllers start
  // at the edge that takes the last list, as in scheduler.v.
  generate
    if (NbrSelect != 0) begin : g_nbr
      localparam [31:0] K32    = NbrMaxNeighbours;
      localparam [31:0] Rad32  = NbrRadius;
      localparam [31:0] None32 = NbrRadiusNone;
      reg  [31:0]   mem_pos [0:NMax-1];
      reg  [31:0]   pos_q;     // the beat's x, y
      reg           feed_q;    // beats left to send
      reg  [15:0]   beat_q;    // robot of the current beat
      wire          robot_ready;
      wire          feed_hs   = feed_q & robot_ready;
      wire          last_beat = (beat_q + 16'd1 == n_q);
      wire [15:0]   fa16 = !feed_q ? 16'd0 : feed_hs ? beat_q + 16'd1 : beat_q;
      wire [AW-1:0] fa   = (fa16 < NMax32[15:0]) ? fa16[AW-1:0] : {AW{1'b0}};
      always @(posedge aclk) begin
        if (wr_state) mem_pos[wr_addr] <= s_axis_step_tdata[31:0];
        pos_q <= (wr_state && wr_addr == fa) ? s_axis_step_tdata[31:0] : mem_pos[fa];
        if (!aresetn) begin
          feed_q <= 1'b0;
          beat_q <= 16'd0;
        end else if (last_in && !refuse) begin
          feed_q <= 1'b1;
          beat_q <= 16'd0;
        end else if (feed_hs) begin
          beat_q <= beat_q + 16'd1;
          if (last_beat) feed_q <= 1'b0;
        end
      end
      wire [NeighbourSelectRobotW-1:0] beat_data =
          ({{(NeighbourSelectRobotW-32){1'b0}}, pos_q}) |
          ({{(NeighbourSelectRobotW-16){1'b0}}, K32[15:0]} << NeighbourSelectRobotMaxNeighboursLsb) |
          ({{(NeighbourSelectRobotW-15){1'b0}}, Rad32[14:0]} << NeighbourSelectRobotNeighbourRadiusLsb) |
          ({{(NeighbourSelectRobotW-1){1'b0}}, None32[0]} << NeighbourSelectRobotRadiusNoneLsb);

      wire                                  list_valid;
      wire [NeighbourSelectNeighboursW-1:0] list_data;
      wire [15:0]                           list_user;
      wire                                  list_last;
      neighbour_select #(
        .NMax         (NMax),
        .MaxNeighbours(8),
        .Lanes        (NbrLanes),
        .GridBits     (NbrGridBits)
      ) u_nbr (
        .aclk                    (aclk),
        .aresetn                 (aresetn),
        .s_axis_robot_tvalid     (feed_q),
        .s_axis_robot_tready     (robot_ready),
        .s_axis_robot_tdata      (beat_data),
        .s_axis_robot_tuser      (beat_q),
        .s_axis_robot_tlast      (last_beat),
        .m_axis_neighbours_tvalid(list_valid),
        .m_axis_neighbours_tready(1'b1),
        .m_axis_neighbours_tdata (list_data),
        .m_axis_neighbours_tuser (list_user),
        .m_axis_neighbours_tlast (list_last)
      );

      // The first `count` ids in increasing order (odd-even transposition).
      wire [15:0] count = list_data[NeighbourSelectNeighboursCountLsb +: 16];
      reg  [127:0] ids;
      reg  [15:0]  tmp;
      integer sl, st;
      always @(*) begin
        tmp = 16'd0;
        for (sl = 0; sl < 8; sl = sl + 1) begin
          ids[16*sl +: 16] = (sl < count) ? list_data[NeighbourSelectNeighboursId0Lsb + sl*NeighbourSelectNeighboursId0Span +: 16]
                                          : 16'hFFFF;
        end
        for (st = 0; st < 8; st = st + 1) begin
          for (sl = st % 2; sl < 7; sl = sl + 2) begin
            if (ids[16*sl +: 16] > ids[16*(sl+1) +: 16]) begin
              tmp = ids[16*sl +: 16];
              ids[16*sl +: 16] = ids[16*(sl+1) +: 16];
              ids[16*(sl+1) +: 16] = tmp;
            end
          end
        end
      end
      assign list_we    = list_valid;
      assign list_robot = (list_user < NMax32[15:0]) ? list_user[AW-1:0] : {AW{1'b0}};
      assign list_word  = {ids, count};
      assign nbr_done   = (state_q == S_NBR) & list_valid & list_last;
      assign start      = nbr_done;
      wire unused_nbr = ^{K32[31:16], Rad32[31:15], None32[31:1], list_data, start_q};
    end else begin : g_all
      assign list_we    = 1'b0;
      assign list_robot = {AW{1'b0}};
      assign list_word  = 144'd0;
      assign nbr_done   = 1'b0;
      assign start      = start_q;
      wire unused_list = ^{list_we, list_robot, list_word};
    end
  endgenerate

  // Set bits of a controller vector (claims, overflowed predictions).
  function automatic [15:0] popcount(input [C-1:0] v);
    integer i;
    begin
      popcount = 16'd0;
      for (i = 0; i < C; i = i + 1) begin
        popcount = popcount + {15'd0, v[i]};
      end
    end
  endfunction
  // --- next_free: the dispatcher -----------------------------------------------------
  // The claims raised at one edge are granted at the next, the robots in
  // order, lowest controller first (claimant c gets next_q plus the claims
  // below it); a grant of n_robots or more is "none left".
  generate
    for (c = 0; c < C; c = c + 1) begin : g_grant
      if (NextFree != 0) begin : g_on
        reg [15:0] below;
        integer b;
        always @(*) begin
          below = 16'd0;
          for (b = 0; b < c; b = b + 1) below = below + {15'd0, claim[b]};
        end
        assign grant[c*16 +: 16] = next_q + below;
      end else begin : g_off
        assign grant[c*16 +: 16] = 16'd0;
      end
    end
  endgenerate
  wire [15:0] claims = popcount(claim);

  // --- the command banks and the commands stream ---------------------------------
  // Interleaved: bank w holds controller w's k-th command at entry k, robot
  // o at bank o mod C, entry o / C. next_free: bank w holds controller w's
  // commands at their robots' entries with a valid bit each; robot o is in
  // the bank whose bit is set. The stream reads at the next edge the next
  // robot's entry with a handshake (read ahead), else the shown one's.
  wire           adv     = cmd_hs & (state_q == S_RUN || state_q == S_OUT);
  wire           ob_wrap = ({{(32-BW){1'b0}}, ob_q} + 32'd1 == C32);
  wire [BW-1:0]  ob_next = ob_wrap ? {BW{1'b0}} : ob_q + {{(BW-1){1'b0}}, 1'b1};
  wire [ECW-1:0] oe_next = (NextFree != 0 || ob_wrap) ? oe_q + {{(ECW-1){1'b0}}, 1'b1} : oe_q;
  wire [ECW-1:0] oe_rd   = adv ? oe_next : oe_q;
  wire [C-1:0]   holds;     // next_free: bank w holds robot oe_rd's command (the write forwarded)
  reg  [BW-1:0]  holder;
  integer        hb;
  always @(*) begin
    holder = {BW{1'b0}};
    for (hb = 0; hb < C; hb = hb + 1) begin
      if (holds[hb]) holder = hb[BW-1:0];
    end
  end
  wire [BW-1:0]  ob_rd   = (NextFree != 0) ? holder : adv ? ob_next : ob_q;
  reg  [BW-1:0]  ob_word_q;
  wire [C*80-1:0] cmd_words;
  generate
    for (w = 0; w < C; w = w + 1) begin : g_cmd_bank
      reg  [79:0] mem_cmd [0:EC-1];
      reg  [79:0] word_q;
      wire [15:0] wr16 = cmd_robot[w*16 +: 16];
      wire [ECW-1:0] wk = (NextFree != 0) ? wr16[ECW-1:0] : ck_q[w*ECW +: ECW];
      always @(posedge aclk) begin
        if (cmd_we[w]) mem_cmd[wk] <= cmd_wdata[w*80 +: 80];
        word_q <= (cmd_we[w] && wk == oe_rd) ? cmd_wdata[w*80 +: 80] : mem_cmd[oe_rd];
      end
      assign cmd_words[w*80 +: 80] = word_q;
      // next_free: a valid bit per robot entry, cleared with each step and
      // set by this bank's own controller only. (One vector of all banks'
      // bits, indexed by writer, made each write decode every bank's bits:
      // about 300 LUTs a robot at 16 controllers.)
      if (NextFree != 0) begin : g_valid
        reg [ECP-1:0] valid_q;
        always @(posedge aclk) begin
          if (!aresetn || state_q == S_CHECK) valid_q <= {ECP{1'b0}};
          else if (cmd_we[w]) valid_q[wk] <= 1'b1;
        end
        assign holds[w] = valid_q[oe_rd] || (cmd_we[w] && wk == oe_rd);
      end else begin : g_no_valid
        assign holds[w] = 1'b0;
      end
      wire unused_wr = ^wr16;
    end
  endgenerate
  always @(posedge aclk) ob_word_q <= ob_rd;

  wire [15:0] ovf_now = popcount(pred_we & pred_wovf);

  integer i;
  always @(posedge aclk) begin
    if (!aresetn) begin
      state_q <= S_LOAD;
      k_q     <= 16'd0;
      n_q     <= 16'd0;
      ovf_q   <= 16'd0;
      out_q   <= 16'd0;
      ob_q    <= {BW{1'b0}};
      oe_q    <= {ECW{1'b0}};
      start_q <= 1'b0;
      pk_q    <= {(C*EW){1'b0}};
      ck_q    <= {(C*ECW){1'b0}};
      next_q  <= 16'd0;
    end else begin
      start_q <= 1'b0;
      next_q  <= next_q + claims;
      for (i = 0; i < C; i = i + 1) begin
        if (pred_we[i]) pk_q[i*EW +: EW] <= pk_q[i*EW +: EW] + {{(EW-1){1'b0}}, 1'b1};
        if (cmd_we[i])  ck_q[i*ECW +: ECW] <= ck_q[i*ECW +: ECW] + {{(ECW-1){1'b0}}, 1'b1};
      end
      ovf_q <= ovf_q + ovf_now;
      case (state_q)
        S_LOAD: begin
          if (step_hs) k_q <= beats;
          if (last_in) begin
            k_q <= 16'd0;
            if (refuse) begin
              state_q <= S_REFUSE;
            end else begin
              state_q <= S_CHECK;
              n_q     <= s_axis_step_tuser;
            end
          end
        end
        S_CHECK: begin
          state_q <= S_START;
          start_q <= (NbrSelect == 0);
          ovf_q   <= 16'd0;
          pk_q    <= {(C*EW){1'b0}};
          ck_q    <= {(C*ECW){1'b0}};
          out_q   <= 16'd0;
          ob_q    <= {BW{1'b0}};
          oe_q    <= {ECW{1'b0}};
          next_q  <= 16'd0;
        end
        S_START: state_q <= (NbrSelect != 0) ? S_NBR : S_RUN;
        S_NBR:   if (nbr_done) state_q <= S_RUN;
        S_RUN, S_OUT: begin
          if (all_commanded) state_q <= S_OUT;
          if (adv) begin
            out_q <= out_q + 16'd1;
            ob_q  <= ob_next;
            oe_q  <= oe_next;
            if (out_q + 16'd1 == n_q) begin
              state_q <= S_LOAD;
              n_q     <= 16'd0;
            end
          end
        end
        S_REFUSE: if (cmd_hs) state_q <= S_LOAD;
        default: state_q <= S_LOAD;
      endcase
    end
  end

  wire show = all_commanded | (state_q == S_OUT);
  assign s_axis_step_tready     = (state_q == S_LOAD);
  assign m_axis_commands_tvalid = show | (state_q == S_REFUSE);
  assign m_axis_commands_tdata  = (state_q == S_REFUSE) ? 80'd0 : cmd_words[ob_word_q*80 +: 80];
  assign m_axis_commands_tuser  = (state_q == S_REFUSE) ? 16'hFFFF : ovf_q;
  assign m_axis_commands_tlast  = (state_q == S_REFUSE) | (out_q + 16'd1 == n_q);

  wire unused = ^{pred_unused, pred_ovf_unused, cmd_unused, pred_robot, cmd_robot, E32, NMax32[31:16], C32[31:16]};

`ifndef SYNTHESIS
  axis_checker #(.DataWidth(80), .UserWidth(16)) u_commands_check (
    .aclk(aclk), .aresetn(aresetn), .tvalid(m_axis_commands_tvalid), .tready(m_axis_commands_tready),
    .tdata(m_axis_commands_tdata), .tuser(m_axis_commands_tuser), .tlast(m_axis_commands_tlast));
`endif
endmodule

`default_nettype wire
