// Robot controller (the thesis' "integrator", thesis 3.2.4-3.2.6): one
// robot's control step, bit-exact with golden::robot_controller
// (tlm/golden/robot_controller.cpp, path_planner.cpp). The units are outside:
// the controller is an AXI4-Stream master on five channels (UM, CD, VS,
// CORDIC translate, CORDIC rotate) and issues exactly the golden Datapath's
// calls, in order, with the same TDATA. docs/rtl_robot_controller.md is the contract
// (ports, timing T1..T6); the TLM controller mirrors its cycles.
//
// Step: start -> prediction (UM; v = a = 0 if reached[Index]) -> barrier
// (all_predicted) -> reached: idle command; otherwise
//   Policy 0 (thesis): [free_steps >= K: translate, rotate (path planner)]
//     loop: UM(candidate) -> CD batch against the others -> free: commit;
//     collided after MaxIterations selector calls: fallback; else VS -> loop.
//   Policy 1 (rvo): translate -> [RightHandRule: CD batch, near check] ->
//     rotate (planner, biased right if someone is close ahead) -> candidates
//     c = 0 (preferred), 1.. (VS index c), at most min(RvoTable,
//     MaxIterations + 1): UM -> CD batch (reciprocal 2v' - v_i against
//     robots that have not reached) -> free: commit; none: fallback.
//   MakeWay = 1 (rvo, n_robots > 1: golden run_make_way), a reached robot
//     does not idle: CD batch against every other robot j (j at its sampled
//     position moving along its planner offset, me standing still, r2 =
//     MakeWayLineR2) -> the first j that has not reached, is on a detour
//     (free_steps >= WaitSteps) and is approaching, in_cone and r_sq <
//     MakeWayReachR2: one CD call (j's offset turned 90 degrees left:
//     approaching = I am on its left) -> translate (j's offset) -> rotate
//     (speed MakeWayOffset * 8 * gain, heading the bearing -/+ 90 degrees)
//     -> the rvo candidates as above; command made_way, free_steps
//     unchanged. No such j: the idle command.
// Overlap = 1 (the TLM's controller_schedule "overlapped"): the planner's
// translate and the right-hand rule's batch need only the sampled states,
// so they go out with the prediction at T2 (S_PLAN); the rotate follows the
// later of their results; the candidate's UM waits for this robot's own
// prediction (S_PWAIT) and its CD batch for all_predicted (S_BWAIT). The
// same calls, in the same order per channel; a thesis robot before K free
// steps issues its candidate's UM after its prediction, without the barrier.
// A CD batch is the n_robots - 1 requests against every j != Index, j <
// n_robots, in increasing j (candidates_per_batch = 1). With Select = 1 a
// candidate's batch goes only to the robots set in `neighbours` (this
// robot's selected neighbours, golden's `others_`), still in increasing j;
// the right-hand rule's batch still senses every other robot.
//
// Formats: positions Q5.11 m, velocities Q5.11 m/s, accelerations Q5.11
// m/s^2; CORDIC x/y/magnitude Fix16_14, phases Fix16_13 rad; r2 Q10.22 m^2.
//   states[j*144 +: 144]: x y vx vy ax ay tx ty (int16) free_steps (uint16),
//     field k at bits [16k +: 16].
//   predicted[j*64 +: 64], pred: xnew ynew vxnew vynew (Q5.11).
//   cmd [79:0]: [15:0] vx, [31:16] vy (Q5.11), [47:32] iterations,
//     [63:48] free_steps, [64] reached, [65] avoided, [66] fallback,
//     [67] biased, [68] overflow, [69] made_way, [79:70] 0.
// TDATA of the channels: docs/interfaces.md (byte 0 = TDATA[7:0]); the
// rotate request is x, y, phase in one 48-bit beat. Request TUSER = Index,
// TLAST = 1; result TUSER/TLAST are ignored, result TREADY is always high.
//
// Timing: every request TVALID and every decision is a register; a batch's
// beats go back to back; the next batch (or cmd_valid) follows the edge that
// took the previous batch's last result (docs/rtl_robot_controller.md T1..T6).
// A start is taken only while idle (a start while busy is ignored); it
// clears pred_done, pred, pred_overflow, cmd_valid and cmd. A start with
// Index >= n_robots leaves the controller idle (no such robot this step).
// n_robots is registered at start; states, reached and (once all_predicted
// is high) predicted must stay stable until the step's cmd_valid.
//
// Shared = 1 (the TLM's "controllers": C; docs/rtl_scheduler_shared.md):
// controller Index serves robots Index, Index + Controllers, ... below
// n_robots, whose words it reads from the scheduler's memories instead of
// the buses (states, reached, predicted, neighbours are then unused): rd_addr
// names the robot whose rd_state / rd_reached / rd_pred show after the next
// edge (a registered read, the address one cycle ahead). Each read burst
// waits ReadCycles (1..64) edges for its first word, as the TLM's
// state_read_cycles: the prediction batch (one UM beat per robot, TUSER the
// robot, results in order, each written through pred_we), each robot's step
// (its state, flag and prediction) and each CD batch (make way's two
// too: the side call reads robot j's words again). Commands go out through
// cmd_we / cmd_robot / cmd_wdata at the edge that decides them; pred_done
// rises with the last prediction, cmd_valid with the last command (cmd stays
// 0). With Select the robot's neighbours come with its words as rd_nbrs, a
// neighbour_select list (count, then ids) with the ids in increasing order.
// NextFree = 1 (controller_dispatch "next_free"): after the barrier and
// after each command the controller raises claim; the edge after, it takes
// grant_robot (its robot, or n_robots or more: none left, and it is done).
// Overlap must be 0.
// Reset: synchronous, active low, clears every register: the data registers
// too, since the request TDATA, pred and cmd show them while idle.
`default_nettype none
`include "mrca_axis_widths.vh"

module robot_controller #(
  parameter integer NMax          = 8,
  parameter integer Index         = 0,        // this robot, 0..NMax-1
  parameter integer Policy        = 1,        // 0 thesis, 1 rvo
  parameter integer T             = 26,       // UM prediction time (raw)
  parameter [31:0]  R2            = 32'd429496,   // Q10.22 m^2
  parameter [31:0]  R2Reached     = 32'd352741,   // Q10.22 m^2, against a robot at its target
  // rvo: at most these against a candidate at speed level 0 (the stop), 1, 2
  // and 3 of 4 (r2_levels; 32'hFFFFFFFF: no limit).
  parameter [31:0]  R2Level0      = 32'd241592,   // Q10.22 m^2, (0.24 m)^2
  parameter [31:0]  R2Level1      = 32'd251761,   // (0.245 m)^2
  parameter [31:0]  R2Level2      = 32'd305765,   // (0.27 m)^2
  parameter [31:0]  R2Level3      = 32'd365009,   // (0.295 m)^2
  parameter [31:0]  NearR2        = 32'd4194304,  // Q10.22 m^2, right-hand rule
  parameter integer FreeStepsK    = 8,        // thesis: planner after K free steps
  parameter integer MaxIterations = 80,       // selector calls per step
  parameter integer RightHandRule = 1,        // rvo only
  parameter integer VMax          = 819,      // Q5.11 m/s
  parameter integer GainQ8_8      = 256,      // 1/s, unsigned Q8.8
  parameter integer Bias          = 2860,     // Fix16_13 rad (20 degrees)
  // rvo detour: after WaitSteps steps stopped short of the target (0: never),
  // head DetourBias right of the target for DetourSteps steps; the count
  // travels in free_steps (WaitSteps 0: the collision-free count, as thesis).
  parameter integer WaitSteps     = 5,        // steps
  parameter integer DetourSteps   = 10,       // steps
  parameter integer DetourBias    = 12868,    // Fix16_13 rad (90 degrees)
  // rvo make way (golden MakeWayParams): a robot at its target steps
  // MakeWayOffset aside for a detouring robot within reach whose line
  // passes within the line radius (0: it idles).
  parameter integer MakeWay        = 0,
  parameter [31:0]  MakeWayReachR2 = 32'd1509949,  // Q10.22 m^2, (0.6 m)^2
  parameter [31:0]  MakeWayLineR2  = 32'd513802,   // Q10.22 m^2, (0.35 m)^2
  parameter integer MakeWayOffset  = 410,          // Q5.11 m, 1..4095 (0.2 m)
  parameter integer RvoTable      = 65,       // rvo_candidate_rom(default).size()
  parameter integer Select        = 0,        // 1: candidates checked against `neighbours` only
  parameter integer Overlap       = 0,        // 1: planner beside the prediction (controller_schedule "overlapped")
  parameter integer Shared        = 0,        // 1: robots Index + k Controllers, words from memory ports
  parameter integer Controllers   = 1,        // Shared: the controllers sharing the robots, 1..NMax
  parameter integer ReadCycles    = 1,        // Shared: edges from a burst's first address to its first word, 1..64
  parameter integer NextFree      = 0         // Shared: 1 the next free controller takes the next robot (claim / grant)
) (
  input  wire                aclk,
  input  wire                aresetn,  // synchronous, active low

  input  wire [15:0]         n_robots,
  input  wire                start,
  input  wire [NMax*144-1:0] states,
  input  wire [NMax-1:0]     reached,
  input  wire [NMax*64-1:0]  predicted,
  input  wire                all_predicted,
  // Select = 1: robot j is a neighbour of this one (bit Index is 0); read
  // from the first candidate batch on, stable until cmd_valid.
  input  wire [NMax-1:0]     neighbours,

  output wire                pred_done,
  output wire [63:0]         pred,
  output wire                pred_overflow,
  output wire                cmd_valid,
  output wire [79:0]         cmd,

  // Shared = 1: the memory ports (inputs unused otherwise; outputs 0).
  output wire [15:0]         rd_addr,
  input  wire [143:0]        rd_state,
  input  wire                rd_reached,
  input  wire [63:0]         rd_pred,
  input  wire [143:0]        rd_nbrs,     // Select: count [15:0], ids [16+16k +: 16] increasing
  output wire                pred_we,     // pred_wdata / pred_wovf are robot pred_robot's prediction
  output wire [15:0]         pred_robot,
  output wire [63:0]         pred_wdata,
  output wire                pred_wovf,
  output wire                cmd_we,      // cmd_wdata is robot cmd_robot's command
  output wire [15:0]         cmd_robot,
  output wire [79:0]         cmd_wdata,
  output wire                claim,       // NextFree: this controller wants a robot
  input  wire [15:0]         grant_robot, // ... its robot, the edge after claim (>= n_robots: none)

  output wire                m_axis_um_tvalid,
  input  wire                m_axis_um_tready,
  output wire [`MRCA_UPDATE_UNIT_STATE_W-1:0]          m_axis_um_tdata,
  output wire [15:0]         m_axis_um_tuser,
  output wire                m_axis_um_tlast,
  input  wire                s_axis_um_tvalid,
  output wire                s_axis_um_tready,
  input  wire [`MRCA_UPDATE_UNIT_PREDICTION_W-1:0]     s_axis_um_tdata,
  input  wire [15:0]         s_axis_um_tuser,
  input  wire                s_axis_um_tlast,

  output wire                m_axis_cd_tvalid,
  input  wire                m_axis_cd_tready,
  output wire [`MRCA_COLLISION_UNIT_PAIR_W-1:0]        m_axis_cd_tdata,
  output wire [15:0]         m_axis_cd_tuser,
  output wire                m_axis_cd_tlast,
  input  wire                s_axis_cd_tvalid,
  output wire                s_axis_cd_tready,
  input  wire [`MRCA_COLLISION_UNIT_RESULT_W-1:0]      s_axis_cd_tdata,
  input  wire [15:0]         s_axis_cd_tuser,
  input  wire                s_axis_cd_tlast,

  output wire                m_axis_vs_tvalid,
  input  wire                m_axis_vs_tready,
  output wire [`MRCA_VELOCITY_SELECTOR_CANDIDATE_W-1:0] m_axis_vs_tdata,
  output wire [15:0]         m_axis_vs_tuser,
  output wire                m_axis_vs_tlast,
  input  wire                s_axis_vs_tvalid,
  output wire                s_axis_vs_tready,
  input  wire [`MRCA_VELOCITY_SELECTOR_VELOCITY_W-1:0]  s_axis_vs_tdata,
  input  wire [15:0]         s_axis_vs_tuser,
  input  wire                s_axis_vs_tlast,

  output wire                m_axis_translate_tvalid,
  input  wire                m_axis_translate_tready,
  output wire [`MRCA_CORDIC_TRANSLATE_REQUEST_W-1:0]    m_axis_translate_tdata,
  output wire [15:0]         m_axis_translate_tuser,
  output wire                m_axis_translate_tlast,
  input  wire                s_axis_translate_tvalid,
  output wire                s_axis_translate_tready,
  input  wire [`MRCA_CORDIC_TRANSLATE_RESPONSE_W-1:0]   s_axis_translate_tdata,
  input  wire [15:0]         s_axis_translate_tuser,
  input  wire                s_axis_translate_tlast,

  output wire                m_axis_rotate_tvalid,
  input  wire                m_axis_rotate_tready,
  output wire [`MRCA_CORDIC_ROTATE_REQUEST_W-1:0]       m_axis_rotate_tdata,
  output wire [15:0]         m_axis_rotate_tuser,
  output wire                m_axis_rotate_tlast,
  input  wire                s_axis_rotate_tvalid,
  output wire                s_axis_rotate_tready,
  input  wire [`MRCA_CORDIC_ROTATE_RESPONSE_W-1:0]      s_axis_rotate_tdata,
  input  wire [15:0]         s_axis_rotate_tuser,
  input  wire                s_axis_rotate_tlast
);

`include "mrca_axis_fields.vh"

  // --- beats: fields at their places (mrca_axis_fields.vh), pads and
  // reserved bits 0 ------------------------------------------------------------
  function automatic [UpdateUnitStateW-1:0] pack_state;
    input [15:0] x, y, vx, vy, ax, ay, t;
    begin
      pack_state = {UpdateUnitStateW{1'b0}};
      pack_state[UpdateUnitStateXLsb +: 16]  = x;
      pack_state[UpdateUnitStateYLsb +: 16]  = y;
      pack_state[UpdateUnitStateVxLsb +: 16] = vx;
      pack_state[UpdateUnitStateVyLsb +: 16] = vy;
      pack_state[UpdateUnitStateAxLsb +: 16] = ax;
      pack_state[UpdateUnitStateAyLsb +: 16] = ay;
      pack_state[UpdateUnitStateTLsb +: 16]  = t;
    end
  endfunction

  function automatic [CollisionUnitPairW-1:0] pack_pair;
    input [15:0] x1, y1, vx1, vy1, x2, y2, vx2, vy2;
    input [31:0] r2;
    begin
      pack_pair = {CollisionUnitPairW{1'b0}};
      pack_pair[CollisionUnitPairX1Lsb +: 16]  = x1;
      pack_pair[CollisionUnitPairY1Lsb +: 16]  = y1;
      pack_pair[CollisionUnitPairVx1Lsb +: 16] = vx1;
      pack_pair[CollisionUnitPairVy1Lsb +: 16] = vy1;
      pack_pair[CollisionUnitPairX2Lsb +: 16]  = x2;
      pack_pair[CollisionUnitPairY2Lsb +: 16]  = y2;
      pack_pair[CollisionUnitPairVx2Lsb +: 16] = vx2;
      pack_pair[CollisionUnitPairVy2Lsb +: 16] = vy2;
      pack_pair[CollisionUnitPairR2Lsb +: 32]  = r2;
    end
  endfunction

  function automatic [VelocitySelectorCandidateW-1:0] pack_candidate;
    input [15:0] vx, vy, speed, phase, index;
    begin
      pack_candidate = {VelocitySelectorCandidateW{1'b0}};
      pack_candidate[VelocitySelectorCandidateVxLsb +: 16]    = vx;
      pack_candidate[VelocitySelectorCandidateVyLsb +: 16]    = vy;
      pack_candidate[VelocitySelectorCandidateSpeedLsb +: 16] = speed;
      pack_candidate[VelocitySelectorCandidatePhaseLsb +: 16] = phase;
      pack_candidate[VelocitySelectorCandidateIndexLsb +: 16] = index;
    end
  endfunction

  // The rotate request: the cartesian beat, then the phase beat above it.
  function automatic [CordicRotateRequestW-1:0] pack_rotate;
    input [15:0] x, y, phase;
    begin
      pack_rotate = {CordicRotateRequestW{1'b0}};
      pack_rotate[CordicRotateCartesianXLsb +: 16] = x;
      pack_rotate[CordicRotateCartesianYLsb +: 16] = y;
      pack_rotate[CordicRotateCartesianW + CordicRotatePhasePhaseLsb +: 16] = phase;
    end
  endfunction

  function automatic [CordicTranslateRequestW-1:0] pack_translate;
    input [15:0] x, y;
    begin
      pack_translate = {CordicTranslateRequestW{1'b0}};
      pack_translate[CordicTranslateCartesianXLsb +: 16] = x;
      pack_translate[CordicTranslateCartesianYLsb +: 16] = y;
    end
  endfunction

  // The UM result's four values as the 64-bit {vynew, vxnew, ynew, xnew} of
  // pred / predicted (docs/rtl_robot_controller.md).
  wire [63:0] um_pred = {s_axis_um_tdata[UpdateUnitPredictionVynewLsb +: 16],
                         s_axis_um_tdata[UpdateUnitPredictionVxnewLsb +: 16],
                         s_axis_um_tdata[UpdateUnitPredictionYnewLsb +: 16],
                         s_axis_um_tdata[UpdateUnitPredictionXnewLsb +: 16]};

  generate
    if (Policy != 0 && Policy != 1) begin : g_bad_policy
      initial begin
        $display("%%Error: robot_controller: Policy must be 0 (thesis) or 1 (rvo)");
        $finish;
      end
    end
    if (NMax < 1 || NMax > (Shared != 0 ? 1024 : 255) || Index < 0 || Index >= NMax) begin : g_bad_index
      initial begin
        $display("%%Error: robot_controller: need 1 <= NMax <= 255 (1024 shared) and 0 <= Index < NMax");
        $finish;
      end
    end
    if (Shared != 0 && (Overlap != 0 || Controllers < 1 || Controllers > NMax || Index >= Controllers ||
                        ReadCycles < 1 || ReadCycles > 64)) begin : g_bad_shared
      initial begin
        $display("%%Error: robot_controller: Shared needs Overlap = 0, 1 <= Controllers <= NMax, Index < Controllers, 1 <= ReadCycles <= 64");
        $finish;
      end
    end
    if (NextFree != 0 && (Shared == 0 || NextFree != 1)) begin : g_bad_next_free
      initial begin
        $display("%%Error: robot_controller: NextFree must be 0, or 1 with Shared");
        $finish;
      end
    end
    if (Shared != 0 && Shared != 1) begin : g_bad_shared_flag
      initial begin
        $display("%%Error: robot_controller: Shared must be 0 or 1");
        $finish;
      end
    end
    if (Select != 0 && Select != 1) begin : g_bad_select
      initial begin
        $display("%%Error: robot_controller: Select must be 0 or 1");
        $finish;
      end
    end
    if (Overlap != 0 && Overlap != 1) begin : g_bad_overlap
      initial begin
        $display("%%Error: robot_controller: Overlap must be 0 or 1");
        $finish;
      end
    end
    if ((MakeWay != 0 && MakeWay != 1) || MakeWayOffset < 1 || MakeWayOffset > 4095) begin : g_bad_make_way
      initial begin
        $display("%%Error: robot_controller: MakeWay must be 0 or 1, MakeWayOffset 1..4095");
        $finish;
      end
    end
    if (MaxIterations < 0 || MaxIterations > 65535 || RvoTable < 1 || RvoTable > 65535) begin : g_bad_iter
      initial begin
        $display("%%Error: robot_controller: MaxIterations must fit 16 bits, RvoTable 1..65535");
        $finish;
      end
    end
  endgenerate

  // --- constants --------------------------------------------------------------
  localparam integer Limit = (RvoTable < MaxIterations + 1) ? RvoTable : MaxIterations + 1;
  localparam [31:0]  T32     = T;
  localparam [31:0]  K32     = FreeStepsK;
  localparam [31:0]  MaxIt32 = MaxIterations;
  localparam [31:0]  Limit32 = Limit;
  localparam [31:0]  Gain32  = GainQ8_8;
  localparam [31:0]  Bias32  = Bias;
  localparam [31:0]  DBias32 = DetourBias;
  localparam [31:0]  Wait32  = WaitSteps;
  localparam [31:0]  WaitEnd = WaitSteps + DetourSteps;   // 17 bits suffice
  localparam [31:0]  Index32 = Index;
  localparam [31:0]  Ctrl32  = Controllers;
  localparam [15:0]  Stride  = Ctrl32[15:0];   // Shared: the next robot of this controller
  localparam [31:0]  Read32  = ReadCycles;
  // v_max * 8 clamped to [0, 16384] (Fix16_14); clipping raises overflow in
  // every planner call, as golden path_planner_velocity does.
  localparam integer VMax8   = VMax * 8;
  localparam integer VMaxC   = (VMax8 < 0) ? 0 : ((VMax8 > 16384) ? 16384 : VMax8);
  localparam         VMaxOvf = (VMax8 < 0) || (VMax8 > 16384);
  localparam [31:0]  VMaxC32 = VMaxC;
  localparam signed [17:0] Pi    = 18'sd25736;  // Fix16_13
  localparam signed [17:0] TwoPi = 18'sd51472;
  // Make way: the planner's speed for the point MakeWayOffset aside
  // (distance offset * 8 Fix16_14, shift 0: a constant), the quarter turn.
  localparam integer MwDist    = MakeWayOffset * 8;
  localparam integer MwSpd     = (MwDist * GainQ8_8) / 256;   // both >= 0: the golden >> 8
  localparam integer MwSpeedI  = (MwSpd < VMaxC) ? MwSpd : VMaxC;
  localparam [31:0]  MwSpeed32 = MwSpeedI;
  localparam signed [17:0] Quarter = 18'sd12868;  // pi/2, Fix16_13

  // --- FSM ----------------------------------------------------------------------
  localparam [4:0] S_IDLE    = 5'd0,  // between steps (cmd_valid holds the command)
                   S_PRED    = 5'd1,  // prediction UM request / result
                   S_BARRIER = 5'd2,  // waiting for all_predicted
                   S_TRANS   = 5'd3,  // planner direction: translate (make way: of robot j's offset)
                   S_NEAR    = 5'd4,  // rvo right-hand rule: CD batch, r2 = NearR2
                   S_ROT     = 5'd5,  // planner velocity: rotate
                   S_UM      = 5'd6,  // candidate UM
                   S_CD      = 5'd7,  // candidate CD batch
                   S_VS      = 5'd8,  // next candidate from the selector
                   // Overlap = 1 only:
                   S_PLAN    = 5'd9,  // translate and right-hand-rule batch beside the prediction
                   S_PWAIT   = 5'd10, // candidate ready, own prediction not yet
                   S_BWAIT   = 5'd11, // candidate's UM done, all_predicted not yet
                   // Shared = 1 only:
                   S_RDP     = 5'd12, // the prediction batch's first word is being read
                   S_RDR     = 5'd13, // a robot's own words are being read (its step starts when they show)
                   S_CLAIM   = 5'd14, // NextFree: claim raised, the grant comes at the next edge
                   // MakeWay = 1 only (a reached robot):
                   S_MWSENSE = 5'd15, // CD batch: whose way do I stand in? r2 = MakeWayLineR2
                   S_MWSIDE  = 5'd16; // CD call: which side of robot j's line am I on?

  reg [4:0]  state_q, state_d;
  // Robot ids and counts: IW bits in the registers (8 with a controller per
  // robot, NMax <= 255, as the wired scheduler's ids; 16 shared), 16 in the
  // expressions (the upper bits of the wired ones are constant 0).
  localparam integer IW = (Shared != 0) ? 16 : 8;
  // (The bits above IW are 0 by construction: counts and ids below NMax.)
  /* verilator lint_off UNUSEDSIGNAL */
  function automatic [IW-1:0] idw(input [15:0] v);
    idw = v[IW-1:0];
  endfunction
  /* verilator lint_on UNUSEDSIGNAL */
  reg [IW-1:0] m_r, bsz_r, j_r, req_cnt_r, res_cnt_r;
  wire [15:0] m_q       = {{(16-IW){1'b0}}, m_r};        // others in this step: n_robots - 1
  wire [15:0] bsz_q     = {{(16-IW){1'b0}}, bsz_r};      // requests of the current CD batch
  wire [15:0] j_q       = {{(16-IW){1'b0}}, j_r};        // robot of the current CD request
  wire [15:0] req_cnt_q = {{(16-IW){1'b0}}, req_cnt_r};  // CD requests issued in this batch
  wire [15:0] res_cnt_q = {{(16-IW){1'b0}}, res_cnt_r};  // CD results taken in this batch
  // Shared = 1: the robot whose step runs (and whose prediction beat is
  // shown), the robot of the next prediction result, the words of the robot
  // whose step runs (state, reached), the read wait.
  reg [15:0]  me_id_q;
  reg [15:0]  pres_id_q;
  reg [144:0] me_q;
  reg [6:0]   rw_q;        // edges left of a read wait (0: none)
  reg         cd_arm_q;    // a CD batch waits for its first word
  reg [143:0] nb_q;        // Select: this robot's neighbour list (rd_nbrs)
  reg [2:0]   nb_idx_q;    // ... the slot of the current CD request
  reg         claim_q;     // NextFree: a robot is claimed
  reg        hit_q;        // a CD result of this batch flagged
  reg        um_v_q, cd_v_q, vs_v_q, tr_v_q, rot_v_q;  // request TVALIDs
  reg [63:0] pred_q;       // own prediction (v_i of the reciprocal rule)
  reg        pred_ovf_q;
  reg        pred_done_q;
  reg [63:0] mine_q;       // candidate's UM result: xnew ynew vxnew vynew
  reg [15:0] cand_vx_q, cand_vy_q;  // current candidate (Q5.11)
  reg [15:0] dist_q;       // translate magnitude (Fix16_14, scaled 2^-shift)
  reg [15:0] bearing_q;    // translate phase (Fix16_13)
  reg        biased_q;
  reg        pred_sent_q;  // Overlap: the prediction's request has transferred
  reg        tr_done_q;    // S_PLAN: the translate result is in
  reg        near_done_q;  // S_PLAN: the right-hand-rule batch is in (or not needed)
  reg        ovf_q;        // sticky: some result saturated in this command
  reg [15:0] iter_q;       // thesis: selector calls; rvo: candidate index
  reg        cmd_valid_q;
  reg [79:0] cmd_q;
  // Make way: this command steps aside (made_way; the planner's rotate and
  // the candidates follow robot j's line), the sensing batch's first robot
  // in whose way I stand (found, its id), the side call's answer (I am on
  // j's left), j's offset (the translate's input), and per robot whether it
  // is detouring towards its target (taken with its request: the shared
  // read port shows the robot of the request, not of the result).
  reg          mw_q;
  reg          mw_found_q;
  reg [IW-1:0] mw_j_r;
  reg          mw_left_q;
  reg [12:0]   mw_dx_q, mw_dy_q;

  // --- own state (stable for the step) and the path planner's direction -------
  // Shared: the read port's words while the prediction batch or a robot's
  // read is on (the port then shows that robot), the registered copy after.
  localparam integer Me = Index * 144;
  wire        rd_me  = (state_q == S_RDP) | (state_q == S_PRED) | (state_q == S_RDR);
  wire [144:0] me_w  = (Shared == 0) ? {reached[Index], states[Me +: 144]} :
                       rd_me ? {rd_reached, rd_state} : me_q;
  wire signed [15:0] me_x  = me_w[15:0];
  wire signed [15:0] me_y  = me_w[31:16];
  wire        [15:0] me_vx = me_w[47:32];
  wire        [15:0] me_vy = me_w[63:48];
  wire        [15:0] me_ax = me_w[79:64];
  wire        [15:0] me_ay = me_w[95:80];
  wire signed [15:0] me_tx = me_w[111:96];
  wire signed [15:0] me_ty = me_w[127:112];
  wire        [15:0] me_fs = me_w[143:128];
  // rvo with a detour (WaitSteps 0: none); this robot waited WaitSteps
  // steps (golden detouring()).
  wire               waits  = (Policy == 1) && (WaitSteps != 0);
  wire               detour = waits && (me_fs >= Wait32[15:0]);
  wire               me_reached = me_w[144];
  // The robot of this step (the requests' TUSER) and whether it exists.
  wire        [15:0] me_id = (Shared == 0) ? Index32[15:0] : me_id_q;
  wire               here  = n_robots > Index32[15:0];

  // target - position (17 bits), shifted right by the smallest s (0..5) that
  // brings both components into [-2048, 2048] (the CORDIC's [-1, 1]).
  wire signed [16:0] dx = {me_tx[15], me_tx} - {me_x[15], me_x};
  wire signed [16:0] dy = {me_ty[15], me_ty} - {me_y[15], me_y};

  function automatic fits2048(input signed [16:0] v);
    begin
      fits2048 = (v <= 17'sd2048) && (v >= -17'sd2048);
    end
  endfunction

  reg [2:0] shift;
  reg signed [16:0] dir_x, dir_y;
  integer s;
  always @(*) begin
    shift = 3'd5;
    for (s = 5; s >= 0; s = s - 1) begin
      if (fits2048(dx >>> s) && fits2048(dy >>> s)) shift = s[2:0];
    end
    dir_x = dx >>> shift;
    dir_y = dy >>> shift;
  end

  // The planner's offset of robot (x, y) towards (tx, ty), as above:
  // {shift, dir_y, dir_x} (golden path_planner_offset).
  function automatic [36:0] offset_dir(input signed [15:0] x, input signed [15:0] y,
                                       input signed [15:0] tx, input signed [15:0] ty);
    reg signed [16:0] ddx, ddy;
    reg [2:0] sh;
    integer b;
    begin
      ddx = {tx[15], tx} - {x[15], x};
      ddy = {ty[15], ty} - {y[15], y};
      sh = 3'd5;
      for (b = 5; b >= 0; b = b - 1) begin
        if (fits2048(ddx >>> b) && fits2048(ddy >>> b)) sh = b[2:0];
      end
      offset_dir = {sh, ddy >>> sh, ddx >>> sh};
    end
  endfunction

  // --- the other robot of the current CD request -------------------------------
  // Shared: the read port (rd_addr follows j_q, a handshake ahead).
  reg [143:0] st_j;
  reg [63:0]  pr_j;
  reg         re_j;
  integer k;
  always @(*) begin
    st_j = 144'd0;
    pr_j = 64'd0;
    re_j = 1'b0;
    if (Shared != 0) begin
      st_j = rd_state;
      pr_j = rd_pred;
      re_j = rd_reached;
    end else begin
      for (k = 0; k < NMax; k = k + 1) begin
        if (j_q == k[15:0]) begin
          st_j = states[k * 144 +: 144];
          pr_j = predicted[k * 64 +: 64];
          re_j = reached[k];
        end
      end
    end
  end

  // Next robot after j (skipping this one) and the first one: every other
  // robot for the right-hand rule and without Select; with Select, the
  // candidate batches walk the set bits of `neighbours`.
  // Make way: robot j's line (its planner offset, from its sampled state)
  // and whether it is on a detour towards its target (golden in_whose_way).
  // (Without MakeWay none of it exists.)
  wire [36:0] j_off = (MakeWay != 0) ? offset_dir(st_j[15:0], st_j[31:16], st_j[111:96], st_j[127:112]) : 37'd0;
  wire [15:0] j_dx  = j_off[15:0];    // |dir| <= 2048: 16 bits hold it
  wire [15:0] j_dy  = j_off[32:17];
  wire        j_elig = (MakeWay != 0) && !re_j && waits && (st_j[143:128] >= Wait32[15:0]);

  wire [15:0] j_first_all = (me_id == 16'd0) ? 16'd1 : 16'd0;
  wire [15:0] j_inc       = j_q + 16'd1;
  wire [15:0] j_next_all  = (j_inc == me_id) ? j_q + 16'd2 : j_inc;

  // The lowest set bit of v at or above `from` (NMax if none), and the
  // number of set bits.
  localparam [31:0] NMax32 = NMax;
  function automatic [16:0] next_neighbour(input [NMax-1:0] v, input [16:0] from);
    integer b;
    begin
      next_neighbour = NMax32[16:0];
      for (b = NMax - 1; b >= 0; b = b - 1) begin
        if (v[b] && b >= {15'd0, from}) next_neighbour = b[16:0];
      end
    end
  endfunction
  function automatic [15:0] neighbour_count(input [NMax-1:0] v);
    integer b;
    begin
      neighbour_count = 16'd0;
      for (b = 0; b < NMax; b = b + 1) begin
        neighbour_count = neighbour_count + {15'd0, v[b]};
      end
    end
  endfunction
  wire [16:0] nb_first = next_neighbour(neighbours, 17'd0);
  wire [16:0] nb_next  = next_neighbour(neighbours, {1'b0, j_q} + 17'd1);
  // Shared: the list's slots instead of the mask's bits.
  wire [3:0]  nb_idx_inc = {1'b0, nb_idx_q} + 4'd1;
  wire [15:0] list_next  = nb_q[16 + 16 * nb_idx_inc[2:0] +: 16];
  // Robots a candidate is checked against (0: alone, every candidate free).
  wire [15:0] mc       = (Select == 0) ? m_q : (Shared != 0) ? nb_q[15:0] : neighbour_count(neighbours);
  wire [15:0] j_first  = (Select == 0) ? j_first_all : (Shared != 0) ? nb_q[31:16] : nb_first[15:0];
  wire        walk_nb  = (Select != 0) && (state_q == S_CD);
  wire [15:0] j_next   = !walk_nb ? j_next_all : (Shared != 0) ? list_next : nb_next[15:0];

  // --- request TDATA (from registers and the step's stable inputs) ------------
  // UM: the prediction (current v, a; zero if reached) or the candidate.
  // Overlap: the prediction's request may still wait for TREADY while the
  // controller is in S_PLAN, S_ROT or S_PWAIT (its first UM handshake).
  wire        pred_phase = (state_q == S_PRED) | ((Overlap != 0) & ~pred_sent_q);
  wire [15:0] um_vx = pred_phase ? (me_reached ? 16'd0 : me_vx) : cand_vx_q;
  wire [15:0] um_vy = pred_phase ? (me_reached ? 16'd0 : me_vy) : cand_vy_q;
  wire [15:0] um_ax = (pred_phase && me_reached) ? 16'd0 : me_ax;
  wire [15:0] um_ay = (pred_phase && me_reached) ? 16'd0 : me_ay;
  assign m_axis_um_tdata = pack_state(me_x, me_y, um_vx, um_vy, um_ax, um_ay, T32[15:0]);

  // CD, candidate: rvo reciprocal 2 v' - v_i (saturated) against a robot
  // that has not reached; plain v' otherwise.
  function automatic [16:0] sat_recip(input signed [15:0] vnew, input signed [15:0] vnow);
    reg signed [17:0] r;
    begin
      r = {vnew[15], vnew, 1'b0} - {{2{vnow[15]}}, vnow};
      if (r > 18'sd32767) begin
        sat_recip = {1'b1, 16'h7fff};
      end else if (r < -18'sd32768) begin
        sat_recip = {1'b1, 16'h8000};
      end else begin
        sat_recip = {1'b0, r[15:0]};
      end
    end
  endfunction

  wire [16:0] rx = sat_recip(mine_q[47:32], pred_q[47:32]);  // vxnew of prediction64
  wire [16:0] ry = sat_recip(mine_q[63:48], pred_q[63:48]);  // vynew
  wire        recip = (Policy == 1) && !re_j;
  wire [15:0] cd_vx1 = recip ? rx[15:0] : mine_q[47:32];
  wire [15:0] cd_vy1 = recip ? ry[15:0] : mine_q[63:48];
  wire        recip_ovf = recip && (rx[16] || ry[16]);
  // A robot at its target stands still: its own, usually smaller, radius.
  // rvo: a candidate slower than the preferred speed needs less margin; its
  // speed level is the selector ROM's entry for its index (entry 0, the
  // preferred velocity itself, is the full speed: no limit).
  wire [15:0] lvl_num;
  wire signed [15:0] lvl_heading;
  wire        lvl_hit;
  velocity_selector_rom u_level (.index(iter_q), .speed_num(lvl_num), .heading_offset(lvl_heading), .hit(lvl_hit));
  wire        unused_lvl = lvl_hit;
  // Make way: a candidate a quarter turn or more off the preferred heading
  // counts as waited, as the stop does (golden backing_candidate()).
  wire signed [17:0] lvl_heading18 = {{2{lvl_heading[15]}}, lvl_heading};
  wire        lvl_back = (MakeWay != 0) && (lvl_heading18 >= Quarter || lvl_heading18 <= -Quarter);
  reg  [31:0] lvl_r2;
  always @* begin
    case (lvl_num)
      16'd0:   lvl_r2 = R2Level0;
      16'd1:   lvl_r2 = R2Level1;
      16'd2:   lvl_r2 = R2Level2;
      16'd3:   lvl_r2 = R2Level3;
      default: lvl_r2 = 32'hFFFF_FFFF;
    endcase
  end
  wire [31:0] base_r2 = re_j ? R2Reached : R2;
  wire [31:0] cd_r2 = (Policy == 1 && lvl_r2 < base_r2) ? lvl_r2 : base_r2;
  wire [CollisionUnitPairW-1:0] cd_pair = pack_pair(mine_q[15:0], mine_q[31:16], cd_vx1, cd_vy1,
                                                     pr_j[15:0], pr_j[31:16], pr_j[47:32], pr_j[63:48], cd_r2);
  // CD, right-hand rule: robot j (sampled state) moving at -direction
  // against me standing still; overlap & approaching = close ahead.
  wire [15:0] ux = 16'd0 - dir_x[15:0];
  wire [15:0] uy = 16'd0 - dir_y[15:0];
  wire [CollisionUnitPairW-1:0] cd_near = pack_pair(st_j[15:0], st_j[31:16], ux, uy, me_x, me_y, 16'd0, 16'd0,
                                                     NearR2);
  wire sensing = (state_q == S_NEAR) | (state_q == S_PLAN);  // the right-hand rule's batch
  // Make way's batches (constant 0 without MakeWay: none of its logic is built).
  wire mw_sense = (MakeWay != 0) && (state_q == S_MWSENSE);
  wire mw_side  = (MakeWay != 0) && (state_q == S_MWSIDE);
  // CD, make way: j moving along its line against me standing still (r2 =
  // MakeWayLineR2); then j moving along its line turned 90 degrees left.
  wire [CollisionUnitPairW-1:0] cd_mw_sense = pack_pair(st_j[15:0], st_j[31:16], j_dx, j_dy, me_x, me_y,
                                                         16'd0, 16'd0, MakeWayLineR2);
  wire [CollisionUnitPairW-1:0] cd_mw_side = pack_pair(st_j[15:0], st_j[31:16], 16'd0 - j_dy, j_dx, me_x, me_y,
                                                        16'd0, 16'd0, MakeWayLineR2);
  assign m_axis_cd_tdata = sensing ? cd_near :
                           mw_sense ? cd_mw_sense :
                           mw_side ? cd_mw_side : cd_pair;

  // VS: thesis the collided candidate; rvo the preferred velocity in polar
  // form and the candidate index.
  // Planner speed = min(v_max, (distance << shift) * gain >> 8), heading =
  // bearing - bias, wrapped into [-pi, pi] (one step suffices for int16).
  wire signed [20:0] dist_sh = $signed({{5{dist_q[15]}}, dist_q}) <<< shift;
  wire signed [38:0] spd_p   = dist_sh * $signed({1'b0, Gain32[15:0]});
  wire signed [38:0] spd_g   = spd_p >>> 8;
  wire signed [38:0] vmax_w  = $signed({23'd0, VMaxC32[15:0]});
  // Make way: the point MakeWayOffset aside (a constant speed), bearing j's
  // heading turned 90 degrees towards my side (left: -90 subtracted).
  wire        [15:0] speed   = mw_q ? MwSpeed32[15:0] : (spd_g < vmax_w) ? spd_g[15:0] : VMaxC32[15:0];
  wire signed [17:0] ph_raw  = $signed({{2{bearing_q[15]}}, bearing_q}) -
                               (mw_q     ? (mw_left_q ? -Quarter : Quarter) :
                                detour   ? $signed({{2{DBias32[15]}}, DBias32[15:0]}) :
                                biased_q ? $signed({{2{Bias32[15]}}, Bias32[15:0]}) : 18'sd0);
  wire signed [17:0] ph_w    = (ph_raw > Pi) ? ph_raw - TwoPi :
                               (ph_raw < -Pi) ? ph_raw + TwoPi : ph_raw;
  wire        [15:0] phase   = ph_w[15:0];

  assign m_axis_vs_tdata = (Policy == 0) ? pack_candidate(cand_vx_q, cand_vy_q, 16'd0, 16'd0, 16'd0)
                                         : pack_candidate(16'd0, 16'd0, speed, phase, iter_q);
  // dir * 8: Q5.11 in [-1, 1] m -> Fix16_14, exact (make way: robot j's).
  assign m_axis_translate_tdata = mw_q ? pack_translate({mw_dx_q, 3'b000}, {mw_dy_q, 3'b000})
                                       : pack_translate({dir_x[12:0], 3'b000}, {dir_y[12:0], 3'b000});
  assign m_axis_rotate_tdata = pack_rotate(speed, 16'd0, phase);

  // --- handshakes and results ----------------------------------------------------
  assign m_axis_um_tvalid        = um_v_q;
  assign m_axis_cd_tvalid        = cd_v_q;
  assign m_axis_vs_tvalid        = vs_v_q;
  assign m_axis_translate_tvalid = tr_v_q;
  assign m_axis_rotate_tvalid    = rot_v_q;
  assign m_axis_um_tuser         = me_id;
  assign m_axis_cd_tuser         = me_id;
  assign m_axis_vs_tuser         = me_id;
  assign m_axis_translate_tuser  = me_id;
  assign m_axis_rotate_tuser     = me_id;
  assign m_axis_um_tlast         = 1'b1;
  assign m_axis_cd_tlast         = 1'b1;
  assign m_axis_vs_tlast         = 1'b1;
  assign m_axis_translate_tlast  = 1'b1;
  assign m_axis_rotate_tlast     = 1'b1;
  assign s_axis_um_tready        = 1'b1;
  assign s_axis_cd_tready        = 1'b1;
  assign s_axis_vs_tready        = 1'b1;
  assign s_axis_translate_tready = 1'b1;
  assign s_axis_rotate_tready    = 1'b1;

  wire cd_hs  = cd_v_q & m_axis_cd_tready;
  wire um_hs  = um_v_q & m_axis_um_tready;
  // Results count only in the state that waits for them (none else is
  // outstanding: a batch ends when its last result is in).
  wire um_res  = s_axis_um_tvalid & ((state_q == S_PRED) | (state_q == S_UM));
  wire cd_res  = s_axis_cd_tvalid & (sensing | (state_q == S_CD) | mw_sense | mw_side);
  wire vs_res  = s_axis_vs_tvalid & (state_q == S_VS);
  wire tr_res  = s_axis_translate_tvalid & ((state_q == S_TRANS) | (state_q == S_PLAN));
  // Overlap: a UM result while the prediction is outstanding and the
  // controller is ahead of it is the prediction (the candidate's UM waits
  // for it, so it is the only one in flight).
  wire pred_res_ahead = (Overlap != 0) & s_axis_um_tvalid & ~pred_done_q &
                        ((state_q == S_PLAN) | (state_q == S_ROT) | (state_q == S_PWAIT));
  // The robot's own prediction, in S_PRED or (Overlap) ahead of it.
  wire pred_res = (um_res & (state_q == S_PRED)) | pred_res_ahead;
  wire rot_res = s_axis_rotate_tvalid & (state_q == S_ROT);
  wire cd_last = cd_res & (res_cnt_q + 16'd1 == bsz_q);
  wire cd_flag = sensing ? (s_axis_cd_tdata[CollisionUnitResultOverlapLsb] &
                                      s_axis_cd_tdata[CollisionUnitResultApproachingLsb])
                                     : s_axis_cd_tdata[CollisionUnitResultCollisionLsb];
  wire cd_hit  = hit_q | cd_flag;  // with the batch's last result

  // Make way: the sensing batch's result k is robot k (k < me) or k + 1;
  // its detour flag was taken with its request (bypassed when both are at
  // this edge, a unit with a combinational path).
  wire [16:0] mw_res_d = {1'b0, res_cnt_q} - {1'b0, me_id};   // [16]: k < me
  wire [15:0] mw_res_j = res_cnt_q + {15'd0, !mw_res_d[16]};
  reg         mw_elig_res;
  generate
    if (MakeWay != 0) begin : g_mw_elig
      reg [NMax-1:0] mw_elig_q;
      integer e, w;
      always @(*) begin
        mw_elig_res = 1'b0;
        for (e = 0; e < NMax; e = e + 1) begin
          if (mw_res_j == e[15:0]) mw_elig_res = mw_elig_q[e];
        end
        if (cd_hs && j_q == mw_res_j) mw_elig_res = j_elig;
      end
      always @(posedge aclk) begin
        if (!aresetn) begin
          mw_elig_q <= {NMax{1'b0}};
        end else if (state_q == S_MWSENSE && cd_hs) begin
          for (w = 0; w < NMax; w = w + 1) begin
            if (j_q == w[15:0]) mw_elig_q[w] <= j_elig;
          end
        end
      end
    end else begin : g_no_mw_elig
      wire unused_mw = j_elig;
      always @(*) mw_elig_res = 1'b0;
    end
  endgenerate
  wire [33:0] cd_r_sq  = s_axis_cd_tdata[CollisionUnitResultRSqLsb +: 34];
  wire        mw_cond  = mw_elig_res & s_axis_cd_tdata[CollisionUnitResultApproachingLsb] &
                         s_axis_cd_tdata[CollisionUnitResultInConeLsb] & (cd_r_sq < {2'b00, MakeWayReachR2});
  wire        mw_any   = mw_found_q | mw_cond;            // with the batch's last result
  wire [15:0] mw_jsel  = mw_found_q ? {{(16-IW){1'b0}}, mw_j_r} : mw_res_j;

  // Rotate result -> Q5.11: (x + 4) >>> 3.
  wire [15:0]        rot_x  = s_axis_rotate_tdata[CordicRotateDoutXLsb +: 16];
  wire [15:0]        rot_y  = s_axis_rotate_tdata[CordicRotateDoutYLsb +: 16];
  wire signed [16:0] rot_x4 = $signed({rot_x[15], rot_x}) + 17'sd4;
  wire signed [16:0] rot_y4 = $signed({rot_y[15], rot_y}) + 17'sd4;

  // Commands.
  wire [15:0] fs_inc = (me_fs == 16'hffff) ? 16'hffff : me_fs + 16'd1;
  wire        avoided = (iter_q != 16'd0);
  // rvo: the count a command carries (golden waited()): on a detour it
  // counts on and wraps to 0 at WaitSteps + DetourSteps; otherwise a stop
  // (the table's speed level 0, or the fallback) counts and moving clears it;
  // with make way, backing off counts too.
  wire [16:0] fs_next = {1'b0, me_fs} + 17'd1;
  wire [15:0] fs_detour = (fs_next >= WaitEnd[16:0]) ? 16'd0 : fs_next[15:0];
  // (Thesis, and rvo with WaitSteps 0: the collision-free count.)
  wire [15:0] fs_commit = !waits ? (avoided ? 16'd1 : fs_inc) :
                          detour ? fs_detour : (avoided && (lvl_num == 16'd0 || lvl_back)) ? fs_inc : 16'd0;
  wire [15:0] fs_fallback = !waits ? 16'd0 : detour ? fs_detour : fs_inc;
  // The last CD request may transfer at the edge that takes the batch's last
  // result (a unit with a combinational path): its saturation still counts.
  wire        ovf_now = ovf_q | (cd_hs & recip_ovf & (state_q == S_CD));
  // Make way: the incoming count, unchanged (no detour of its own).
  wire [79:0] cmd_commit = {10'd0, mw_q, ovf_now, biased_q, 1'b0, avoided, 1'b0,
                            mw_q ? me_fs : fs_commit, iter_q, cand_vy_q, cand_vx_q};
  wire [79:0] cmd_fallback = {10'd0, mw_q, ovf_now, biased_q, 1'b1, 1'b0, 1'b0,
                              mw_q ? me_fs : fs_fallback, iter_q, 32'd0};
  wire [79:0] cmd_idle = {15'd0, 1'b1, me_fs, 16'd0, 32'd0};

  // --- Shared: read waits, the robot loop, the memory ports ------------------
  wire        rw_fire   = (Shared != 0) && (rw_q == 7'd1);   // a burst's first word shows
  wire [15:0] next_id   = me_id_q + Stride;                 // this controller's next robot
  wire        next_here = {1'b0, next_id} < {1'b0, n_robots};
  wire        granted   = {1'b0, grant_robot} < {1'b0, n_robots};  // NextFree, in S_CLAIM
  wire        pres_last = !({1'b0, pres_id_q} + {1'b0, Stride} < {1'b0, n_robots});
  wire        beat_last = !({1'b0, me_id_q} + {1'b0, Stride} < {1'b0, n_robots});
  wire        cd_limit  = (Policy == 0 && iter_q >= MaxIt32[15:0]) ||
                          (Policy == 1 && {16'd0, iter_q} + 32'd1 >= Limit32);
  // A reached robot makes way (its words show: S_BARRIER's edge, shared S_RDR's).
  wire        mw_runs  = (MakeWay != 0) && (Policy == 1) && (m_q != 16'd0);
  wire        reached_go = (Shared == 0) ? (state_q == S_BARRIER && all_predicted && me_reached)
                                         : (state_q == S_RDR && rw_fire && me_reached);
  wire        mw_go      = reached_go && mw_runs;
  wire        mw_side_go = mw_sense && cd_last && mw_any;
  wire        mw_idle    = mw_sense && cd_last && !mw_any;
  // The edges that decide this robot's command, and the command (make way:
  // the idle command once the sensing batch found nobody).
  wire        cmd_idle_go = (reached_go && !mw_runs) || mw_idle;
  wire        cmd_load = cmd_idle_go || (state_q == S_UM && um_res && mc == 16'd0) ||
                         (state_q == S_CD && cd_last && (!cd_hit || cd_limit));
  wire [79:0] cmd_next = cmd_idle_go ? cmd_idle :
                         (state_q == S_CD && cd_hit) ? cmd_fallback : cmd_commit;
  // The read port names the robot whose words the next edge must bring: a CD
  // batch's (j, the next one with each handshake), the prediction batch's,
  // else this controller's next robot (read ahead, so that a robot's words
  // are there after ReadCycles edges whatever ended the step before).
  wire        cd_batch = cd_arm_q | (cd_v_q & ~(cd_hs & (req_cnt_q + 16'd1 == bsz_q)));
  wire [15:0] rd_addr_w =
      cd_batch                                   ? ((cd_v_q & cd_hs) ? j_next : j_q) :
      (state_q == S_RDP || state_q == S_PRED)    ? (um_hs ? next_id : me_id_q) :
      (state_q == S_CLAIM)                       ? grant_robot :
      (state_q == S_BARRIER || state_q == S_IDLE) ? Index32[15:0] :
      (state_q == S_RDR && (rw_q != 7'd1 || NextFree != 0)) ? me_id_q : next_id;

  // Unused: result TUSER/TLAST, reserved and pad bits, the parts of wide
  // constants and intermediates that cannot matter.
  wire unused = ^{s_axis_um_tuser, s_axis_um_tlast, s_axis_cd_tuser, s_axis_cd_tlast,
                  s_axis_vs_tuser, s_axis_vs_tlast, s_axis_translate_tuser, s_axis_translate_tlast,
                  s_axis_rotate_tuser, s_axis_rotate_tlast,
                  s_axis_um_tdata[UpdateUnitPredictionW-1:UpdateUnitPredictionOverflowLsb+1],
                  s_axis_cd_tdata[CollisionUnitResultW-1:CollisionUnitResultCollisionLsb+1],
                  s_axis_cd_tdata[CollisionUnitResultWithinHorizonLsb],
                  s_axis_cd_tdata[CollisionUnitResultInConeLsb:0],
                  s_axis_vs_tdata[VelocitySelectorVelocityW-1:VelocitySelectorVelocityValidLsb],
                  s_axis_translate_tdata[CordicTranslateDoutW-1:CordicTranslateDoutOverflowLsb+1],
                  s_axis_rotate_tdata[CordicRotateDoutW-1:CordicRotateDoutOverflowLsb+1],
                  st_j[143:32], dir_x[16:13], dir_y[16:13], spd_g[38:16], rot_x4[2:0], rot_y4[2:0],
                  spd_p[7:0], dist_sh[20], ph_w[17:16], T32[31:16], Gain32[31:16], Bias32[31:16], DBias32[31:16], Wait32[31:16],
                  WaitEnd[31:17],
                  VMaxC32[31:16], Index32[31:16], MaxIt32[31:16], Limit32[31:16],
                  K32[31:16], NMax32[31:17], nb_first[16], nb_next[16],
                  Ctrl32[31:16], Read32[31:7], nb_idx_inc[3], MwSpeed32[31:16], j_off[36:33], j_off[16],
                  mw_res_d[15:0]};

  // Overlap: at the start, does the planner (and the right-hand rule) run
  // beside the prediction? The same conditions as S_BARRIER's and S_TRANS's.
  wire plan_ahead = (Overlap != 0) && !me_reached && (Policy == 1 || me_fs >= K32[15:0]);
  wire near_ahead = plan_ahead && Policy == 1 && RightHandRule != 0 && n_robots != 16'd1;
  // S_PLAN ends at the edge that takes the later of the two results.
  wire plan_done  = (tr_done_q | tr_res) & (near_done_q | cd_last);

  // The CD batches' starts: the right-hand rule's at the start (Overlap) or
  // after the translate; a candidate's after its UM, once all_predicted.
  wire near_after_tr = Policy == 1 && RightHandRule != 0 && m_q != 16'd0;
  wire near_go = (state_q == S_IDLE && start && here && near_ahead) ||
                 (state_q == S_TRANS && tr_res && near_after_tr && !mw_q);
  wire [15:0] near_n = (state_q == S_IDLE) ? n_robots - 16'd1 : m_q;
  wire pair_go = (state_q == S_UM && um_res && mc != 16'd0 && (all_predicted || Overlap == 0)) ||
                 (state_q == S_BWAIT && all_predicted);

  // Next state (two-process FSM: state_d here, state_q registered below,
  // with the registers each transition loads).
  always @(*) begin
    state_d = state_q;
    case (state_q)
      S_IDLE:    if (start && here) state_d = (Shared != 0) ? S_RDP : plan_ahead ? S_PLAN : S_PRED;
      S_RDP:     if (rw_fire) state_d = S_PRED;
      // Overlap: only a reached robot waits for the barrier here; a thesis
      // robot before K takes its current velocity as the candidate.
      S_PRED:    if (um_res && (Shared == 0 || pres_last)) state_d = (Overlap != 0 && !me_reached) ? S_PWAIT : S_BARRIER;
      S_PLAN:    if (plan_done) state_d = S_ROT;
      S_PWAIT:   if (pred_done_q) state_d = S_UM;
      S_BWAIT:   if (all_predicted) state_d = S_CD;
      S_BARRIER: begin
        if (all_predicted && Shared != 0) begin
          state_d = (NextFree != 0) ? S_CLAIM : S_RDR;
        end else if (all_predicted) begin
          if (me_reached) begin
            state_d = mw_runs ? S_MWSENSE : S_IDLE;
          end else if (Policy == 1 || me_fs >= K32[15:0]) begin
            state_d = S_TRANS;
          end else begin
            state_d = S_UM;
          end
        end
      end
      S_TRANS: begin
        if (tr_res) state_d = (near_after_tr && !mw_q) ? S_NEAR : S_ROT;
      end
      S_NEAR:    if (cd_last) state_d = S_ROT;
      S_ROT:     if (rot_res) state_d = pred_done_q ? S_UM : S_PWAIT;
      S_UM: begin
        if (um_res) state_d = (mc == 16'd0) ? S_IDLE : (all_predicted || Overlap == 0) ? S_CD : S_BWAIT;
      end
      S_CD: begin
        if (cd_last) begin
          if (!cd_hit) begin
            state_d = S_IDLE;
          end else if ((Policy == 0 && iter_q >= MaxIt32[15:0]) ||
                       (Policy == 1 && {16'd0, iter_q} + 32'd1 >= Limit32)) begin
            state_d = S_IDLE;
          end else begin
            state_d = S_VS;
          end
        end
      end
      S_VS:      if (vs_res) state_d = S_UM;
      S_CLAIM:   state_d = granted ? S_RDR : S_IDLE;
      S_MWSENSE: if (cd_last) state_d = mw_any ? S_MWSIDE : S_IDLE;
      S_MWSIDE:  if (cd_last) state_d = S_TRANS;
      // Shared: the decisions of S_BARRIER, once this robot's words show.
      S_RDR: begin
        if (rw_fire) begin
          if (me_reached) state_d = mw_runs ? S_MWSENSE : S_RDR;  // idle: its command now; the next robot's read (below)
          else if (Policy == 1 || me_fs >= K32[15:0]) state_d = S_TRANS;
          else state_d = S_UM;
        end
      end
      default:   state_d = S_IDLE;
    endcase
    // Shared: a robot's command starts the next robot's read (NextFree: its
    // claim), or ends the step.
    if (Shared != 0 && cmd_load) state_d = (NextFree != 0) ? S_CLAIM : next_here ? S_RDR : S_IDLE;
  end

  always @(posedge aclk) begin
    if (!aresetn) begin
      state_q     <= S_IDLE;
      m_r         <= {IW{1'b0}};
      bsz_r       <= {IW{1'b0}};
      j_r         <= {IW{1'b0}};
      req_cnt_r   <= {IW{1'b0}};
      res_cnt_r   <= {IW{1'b0}};
      me_id_q     <= 16'd0;
      pres_id_q   <= 16'd0;
      me_q        <= 145'd0;
      rw_q        <= 7'd0;
      cd_arm_q    <= 1'b0;
      nb_q        <= 144'd0;
      nb_idx_q    <= 3'd0;
      claim_q     <= 1'b0;
      hit_q       <= 1'b0;
      um_v_q      <= 1'b0;
      cd_v_q      <= 1'b0;
      vs_v_q      <= 1'b0;
      tr_v_q      <= 1'b0;
      rot_v_q     <= 1'b0;
      pred_q      <= 64'd0;
      pred_ovf_q  <= 1'b0;
      pred_done_q <= 1'b0;
      mine_q      <= 64'd0;
      cand_vx_q   <= 16'd0;
      cand_vy_q   <= 16'd0;
      dist_q      <= 16'd0;
      bearing_q   <= 16'd0;
      biased_q    <= 1'b0;
      pred_sent_q <= 1'b0;
      tr_done_q   <= 1'b0;
      near_done_q <= 1'b0;
      ovf_q       <= 1'b0;
      iter_q      <= 16'd0;
      cmd_valid_q <= 1'b0;
      cmd_q       <= 80'd0;
      mw_q        <= 1'b0;
      mw_found_q  <= 1'b0;
      mw_j_r      <= {IW{1'b0}};
      mw_left_q   <= 1'b0;
      mw_dx_q     <= 13'd0;
      mw_dy_q     <= 13'd0;
    end else begin
      state_q <= state_d;
      // Request handshakes: single-beat batches drop TVALID; a CD batch
      // presents the next robot at once (T3).
      if (um_v_q && m_axis_um_tready) begin
        um_v_q      <= 1'b0;
        pred_sent_q <= 1'b1;
      end
      if (vs_v_q && m_axis_vs_tready) vs_v_q <= 1'b0;
      if (tr_v_q && m_axis_translate_tready) tr_v_q <= 1'b0;
      if (rot_v_q && m_axis_rotate_tready) rot_v_q <= 1'b0;
      if (cd_hs) begin
        req_cnt_r <= idw(req_cnt_q + 16'd1);
        j_r       <= idw(j_next);
        nb_idx_q  <= nb_idx_inc[2:0];
        if (recip_ovf && state_q == S_CD) ovf_q <= 1'b1;
        if (req_cnt_q + 16'd1 == bsz_q) cd_v_q <= 1'b0;
      end
      if (cd_res) begin
        res_cnt_r <= idw(res_cnt_q + 16'd1);
        hit_q     <= hit_q | cd_flag;
      end
      // Results taken in more than one state, each in one place: the
      // prediction, the planner's translate (S_TRANS, S_PLAN) and the
      // right-hand rule's batch (S_NEAR, S_PLAN).
      if (pred_res) begin
        pred_q      <= um_pred;
        pred_ovf_q  <= s_axis_um_tdata[UpdateUnitPredictionOverflowLsb];
        pred_done_q <= 1'b1;  // T5
      end
      if (tr_res) begin
        dist_q    <= s_axis_translate_tdata[CordicTranslateDoutMagnitudeLsb +: 16];
        bearing_q <= s_axis_translate_tdata[CordicTranslateDoutPhaseLsb +: 16];
        if (s_axis_translate_tdata[CordicTranslateDoutOverflowLsb]) ovf_q <= 1'b1;
      end
      if (cd_last && sensing) biased_q <= cd_hit;

      case (state_q)
        S_IDLE: begin
          if (start) begin
            pred_q      <= 64'd0;
            pred_ovf_q  <= 1'b0;
            pred_done_q <= 1'b0;
            cmd_valid_q <= 1'b0;
            cmd_q       <= 80'd0;  // a robot beyond n_robots reports zeros
            m_r         <= idw(n_robots - 16'd1);
            ovf_q       <= 1'b0;
            biased_q    <= 1'b0;
            iter_q      <= 16'd0;
            pred_sent_q <= 1'b0;
            mw_q        <= 1'b0;
            if (here && Shared == 0) begin
              um_v_q  <= 1'b1;  // T2
            end
            if (here && Shared != 0) begin
              me_id_q   <= Index32[15:0];  // the prediction batch's first robot
              pres_id_q <= Index32[15:0];
              rw_q      <= Read32[6:0];
            end
            if (here && plan_ahead) begin
              tr_v_q      <= 1'b1;  // T2, beside the prediction (and near_go's batch)
              tr_done_q   <= 1'b0;
              near_done_q <= !near_ahead;
            end
          end
        end

        S_PRED: begin
          if (um_res) begin
            if (Overlap != 0 && !me_reached) begin
              cand_vx_q <= me_vx;
              cand_vy_q <= me_vy;
            end
          end
        end

        S_PLAN: begin
          if (tr_res) tr_done_q <= 1'b1;
          if (cd_last) near_done_q <= 1'b1;
          if (plan_done) rot_v_q <= 1'b1;
        end

        S_PWAIT: begin
          if (pred_done_q) um_v_q <= 1'b1;
        end

        S_BARRIER: begin
          if (all_predicted && Shared == 0) begin  // Shared: S_RDR decides
            if (me_reached && !mw_runs) begin
              cmd_q       <= cmd_idle;
              cmd_valid_q <= 1'b1;
            end else if (me_reached) begin
              // make way: mw_go starts the sensing batch
            end else if (Policy == 1 || me_fs >= K32[15:0]) begin
              tr_v_q  <= 1'b1;
            end else begin
              cand_vx_q <= me_vx;
              cand_vy_q <= me_vy;
              um_v_q    <= 1'b1;
            end
          end
        end

        S_TRANS: begin
          // else near_go starts the right-hand rule's batch
          if (tr_res && (!near_after_tr || mw_q)) rot_v_q <= 1'b1;
        end

        S_MWSENSE: begin
          if (cd_res && mw_sense && !mw_found_q && mw_cond) begin
            mw_found_q <= 1'b1;
            mw_j_r     <= idw(mw_res_j);
          end
          if (mw_idle) begin
            cmd_q       <= cmd_idle;
            cmd_valid_q <= 1'b1;
          end
          // else mw_side_go starts the side call
        end

        S_MWSIDE: begin
          if (cd_hs && mw_side) begin
            mw_dx_q <= j_dx[12:0];
            mw_dy_q <= j_dy[12:0];
          end
          if (cd_last && mw_side) begin
            mw_left_q <= s_axis_cd_tdata[CollisionUnitResultApproachingLsb];
            mw_q      <= 1'b1;
            tr_v_q    <= 1'b1;  // the translate of j's offset
          end
        end

        S_NEAR: begin
          if (cd_last) rot_v_q <= 1'b1;
        end

        S_ROT: begin
          if (rot_res) begin
            cand_vx_q <= {{2{rot_x4[16]}}, rot_x4[16:3]};
            cand_vy_q <= {{2{rot_y4[16]}}, rot_y4[16:3]};
            if (s_axis_rotate_tdata[CordicRotateDoutOverflowLsb] || VMaxOvf) ovf_q <= 1'b1;
            if (pred_done_q) um_v_q <= 1'b1;  // Overlap: else S_PWAIT issues it
          end
        end

        S_UM: begin
          if (um_res) begin
            mine_q <= um_pred;
            if (mc == 16'd0) begin
              // Alone: every candidate is free, and golden first_free returns
              // before it looks at the UM overflow.
              cmd_q       <= cmd_commit;
              cmd_valid_q <= 1'b1;
            end else begin
              if (s_axis_um_tdata[UpdateUnitPredictionOverflowLsb]) ovf_q <= 1'b1;
              // pair_go starts the batch (Overlap: in S_BWAIT if all_predicted is not yet high)
            end
          end
        end

        S_CD: begin
          if (cd_last) begin
            if (!cd_hit) begin
              cmd_q       <= cmd_commit;  // T6
              cmd_valid_q <= 1'b1;
            end else if ((Policy == 0 && iter_q >= MaxIt32[15:0]) ||
                         (Policy == 1 && {16'd0, iter_q} + 32'd1 >= Limit32)) begin
              cmd_q       <= cmd_fallback;
              cmd_valid_q <= 1'b1;
            end else begin
              if (Policy == 1) iter_q <= iter_q + 16'd1;  // rvo: index of the next candidate
              vs_v_q  <= 1'b1;
            end
          end
        end

        S_VS: begin
          if (vs_res) begin
            cand_vx_q <= s_axis_vs_tdata[VelocitySelectorVelocityVxLsb +: 16];
            cand_vy_q <= s_axis_vs_tdata[VelocitySelectorVelocityVyLsb +: 16];
            if (s_axis_vs_tdata[VelocitySelectorVelocityOverflowLsb]) ovf_q <= 1'b1;
            if (Policy == 0) iter_q <= iter_q + 16'd1;  // thesis: selector calls
            um_v_q  <= 1'b1;
          end
        end

        default: begin end
      endcase

      // A CD batch starts (after the case: no beat of another batch is in
      // flight then): the right-hand rule's against every other robot, or a
      // candidate's against its others.
      if (near_go || pair_go || mw_go || mw_side_go) begin
        cd_v_q    <= 1'b1;
        j_r       <= idw((near_go || mw_go) ? j_first_all : mw_side_go ? mw_jsel : j_first);
        bsz_r     <= idw(near_go ? near_n : mw_go ? m_q : mw_side_go ? 16'd1 : mc);
        mw_found_q <= 1'b0;
        req_cnt_r <= {IW{1'b0}};
        res_cnt_r <= {IW{1'b0}};
        hit_q     <= 1'b0;
        nb_idx_q  <= 3'd0;
        if (Shared != 0) begin
          cd_v_q   <= 1'b0;  // its first word comes ReadCycles edges later
          cd_arm_q <= 1'b1;
          rw_q     <= Read32[6:0];
        end
      end

      // Shared: the read waits, the prediction batch, the robot loop.
      if (Shared != 0) begin
        if (rw_q != 7'd0) rw_q <= rw_q - 7'd1;
        if (mw_go) rw_q <= Read32[6:0];  // its first word: ReadCycles after this robot's own
        if (rw_fire && cd_arm_q) begin
          cd_v_q   <= 1'b1;
          cd_arm_q <= 1'b0;
        end
        if (rw_fire && state_q == S_RDP) um_v_q <= 1'b1;
        if (state_q == S_PRED && um_hs && !beat_last) begin
          um_v_q  <= 1'b1;  // the next robot's beat at once
          me_id_q <= next_id;
        end
        if (pred_res) begin
          pres_id_q   <= pres_id_q + Stride;
          pred_done_q <= pres_last;
        end
        if (state_q == S_BARRIER && all_predicted) begin
          me_id_q <= Index32[15:0];
          rw_q    <= (NextFree != 0) ? 7'd0 : Read32[6:0];
          claim_q <= (NextFree != 0);
        end
        if (state_q == S_CLAIM) begin
          // The grant: read the robot's words, or (none left) the step is done.
          claim_q <= 1'b0;
          if (granted) begin
            me_id_q <= grant_robot;
            rw_q    <= Read32[6:0];
          end else begin
            cmd_valid_q <= 1'b1;
          end
        end
        if (state_q == S_RDR && rw_fire) begin
          // This robot's step starts (S_IDLE's clears, per robot).
          me_q     <= {rd_reached, rd_state};
          pred_q   <= rd_pred;
          nb_q     <= rd_nbrs;
          ovf_q    <= 1'b0;
          biased_q <= 1'b0;
          iter_q   <= 16'd0;
          mw_q     <= 1'b0;
          if (!rd_reached) begin
            if (Policy == 1 || rd_state[143:128] >= K32[15:0]) begin
              tr_v_q <= 1'b1;
            end else begin
              cand_vx_q <= rd_state[47:32];
              cand_vy_q <= rd_state[63:48];
              um_v_q    <= 1'b1;
            end
          end
        end
        if (cmd_load) begin
          cmd_q <= 80'd0;
          if (NextFree != 0) begin
            claim_q     <= 1'b1;
            cmd_valid_q <= 1'b0;
          end else begin
            cmd_valid_q <= !next_here;  // the last robot's command: the step is done
            if (next_here) begin
              me_id_q <= next_id;
              rw_q    <= Read32[6:0];
            end
          end
        end
      end
    end
  end

`ifndef SYNTHESIS
  // The request channels keep the AXI4-Stream rules (a stalled request holds).
  axis_checker #(.DataWidth(UpdateUnitStateW), .UserWidth(16)) u_um_check (
    .aclk(aclk), .aresetn(aresetn), .tvalid(m_axis_um_tvalid), .tready(m_axis_um_tready),
    .tdata(m_axis_um_tdata), .tuser(m_axis_um_tuser), .tlast(m_axis_um_tlast));
  axis_checker #(.DataWidth(CollisionUnitPairW), .UserWidth(16)) u_cd_check (
    .aclk(aclk), .aresetn(aresetn), .tvalid(m_axis_cd_tvalid), .tready(m_axis_cd_tready),
    .tdata(m_axis_cd_tdata), .tuser(m_axis_cd_tuser), .tlast(m_axis_cd_tlast));
  axis_checker #(.DataWidth(VelocitySelectorCandidateW), .UserWidth(16)) u_vs_check (
    .aclk(aclk), .aresetn(aresetn), .tvalid(m_axis_vs_tvalid), .tready(m_axis_vs_tready),
    .tdata(m_axis_vs_tdata), .tuser(m_axis_vs_tuser), .tlast(m_axis_vs_tlast));
  axis_checker #(.DataWidth(CordicTranslateRequestW), .UserWidth(16)) u_translate_check (
    .aclk(aclk), .aresetn(aresetn), .tvalid(m_axis_translate_tvalid), .tready(m_axis_translate_tready),
    .tdata(m_axis_translate_tdata), .tuser(m_axis_translate_tuser), .tlast(m_axis_translate_tlast));
  axis_checker #(.DataWidth(CordicRotateRequestW), .UserWidth(16)) u_rotate_check (
    .aclk(aclk), .aresetn(aresetn), .tvalid(m_axis_rotate_tvalid), .tready(m_axis_rotate_tready),
    .tdata(m_axis_rotate_tdata), .tuser(m_axis_rotate_tuser), .tlast(m_axis_rotate_tlast));
`endif

  assign pred_done     = pred_done_q;
  assign pred          = pred_q;
  assign pred_overflow = pred_ovf_q;
  assign cmd_valid     = cmd_valid_q;
  assign cmd           = cmd_q;
  assign rd_addr       = (Shared != 0) ? rd_addr_w : 16'd0;
  assign pred_we       = (Shared != 0) & pred_res;
  assign pred_robot    = pres_id_q;
  assign pred_wdata    = um_pred;
  assign pred_wovf     = s_axis_um_tdata[UpdateUnitPredictionOverflowLsb];
  assign cmd_we        = (Shared != 0) & cmd_load;
  assign cmd_robot     = me_id_q;
  assign cmd_wdata     = cmd_next;
  assign claim         = claim_q;

endmodule

`default_nettype wire
