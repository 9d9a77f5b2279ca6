// Scheduler: the accelerator's top FSM (thesis 3.2.4 and 3.2.7, TLM twin
// tlm/system/scheduler.*). It takes one control step, runs the target
// checker (golden::target_reached: dx*dx + dy*dy <= Tolerance^2, exact
// integers), starts the existing robots' controllers (rtl/src/robot_controller.v,
// NMax instances), holds the prediction barrier and answers with every
// robot's command. The units (UM, CD, VS, CORDIC) are outside: each
// controller's five AXI4-Stream master channel pairs are ports of this
// module, flattened, robot j's slice at [j*W +: W] (W the channel's TDATA
// width, 16 for TUSER, 1 for TVALID/TREADY/TLAST). docs/rtl_scheduler.md.
//
// Formats (byte 0 = TDATA[7:0], fields little-endian, tlm/system/step_payload.hpp):
//   s_axis_step_tdata [NMax*144-1:0]: robot j's 18 state bytes at [j*144 +: 144]:
//     x y vx vy ax ay tx ty (int16, Q5.11 m, m/s, m/s^2) free_steps (uint16).
//   s_axis_step_tuser [15:0]: n_robots, 1..NMax.
//   m_axis_commands_tdata [NMax*80-1:0]: robot j's 10 command bytes at
//     [j*80 +: 80]: vx vy (int16, Q5.11 m/s) iterations free_steps (uint16)
//     flags (uint8: reached avoided fallback biased overflow in bits 0..4)
//     reserved (0); robots >= n_robots all zero.
//   m_axis_commands_tuser [15:0]: number of existing robots whose prediction
//     overflowed (the step counter `overflows` adds it to the commands'
//     overflow flags); 16'hFFFF for a refused step (below).
//   TLAST = 1 on the commands beat; the step's TLAST is ignored.
//
// Timing (cycles of aclk; the TLM scheduler mirrors it, SchedulerCycles = 2):
//   edge A   the step is accepted (s_axis_step_tready is high exactly while
//            idle); states registered;
//   A .. A+1 target checker, first half: dx = tx - x, dy = ty - y (17 bits)
//            and their squares (32 bits), registered at A+1;
//   A+1..A+2 second half: square sum and compare (combinational from those
//            registers, so `reached` is stable from before A+2 until the next
//            step's A+1); `start` (registered at A+1) is high for the
//            existing controllers, which sample it at A+2: their prediction
//            requests are valid from just after A+2;
//   then     all_predicted = AND of the existing controllers' pred_done
//            (combinational, the controllers sample it); the commands beat is
//            valid from just after the edge h at which the last existing
//            controller's cmd_valid rose (combinational AND of the registered
//            cmd_valid, so in the same cycle), and stays valid with stable
//            TDATA/TUSER until taken: the controllers hold cmd until their
//            next start, which comes only after the next step;
//   edge C   the commands handshake; idle (step TREADY high) from just after C.
// Neighbour selection (NbrSelect = 1; the TLM scheduler's when the
// parameters select neighbours): from edge A + 1 the scheduler streams the
// registered positions, one beat per robot and clock, into its
// neighbour_select (rtl/src/neighbour_select.v; every beat carries
// NbrMaxNeighbours, NbrRadius, NbrRadiusNone), stores each robot's list as
// a mask of NMax bits, and starts the controllers at the edge that takes the
// last list, A + n^2 + n + 4 with one lane of all pairs (the block's latency,
// docs/rtl_neighbour_select.md; with NbrGridBits > 0 the spatial grid's,
// which depends on where the robots are), instead of A + 2. Each controller then checks its candidates against its
// mask only (rtl/src/robot_controller.v, Select = 1).
//
// Robots >= n_robots do not exist: their controllers get no start and count
// as done (their stale pred_done / cmd_valid are masked out).
//
// Refused step: n_robots 0 or > NMax is accepted like any other, starts no
// controller and is answered at once (commands beat valid from just after A)
// with all-zero TDATA and TUSER = 16'hFFFF, which no overflow count can be
// (the TLM scheduler answers a mis-sized step with an error response).
//
// Reset: synchronous, active low; clears the scheduler and every controller
// but the target checker's squares (read only after a step's check).
`default_nettype none
`include "mrca_axis_widths.vh"

module scheduler #(
  parameter integer NMax            = 8,        // robot slots (controllers), 1..255
  parameter integer Policy          = 1,        // 0 thesis, 1 rvo
  // The controller's parameters, passed through (docs/rtl_robot_controller.md;
  // defaults = golden::default_params(rvo), thesis values in brackets).
  parameter integer T               = 26,       // UM prediction time, raw [1]
  parameter [31:0]  R2              = 32'd429496,   // Q10.22 m^2, combined radius^2 [0x318FC]
  parameter [31:0]  R2Reached       = 32'd352741,   // Q10.22 m^2, the same against a robot at its target [0x318FC]
  parameter [31:0]  R2Level0        = 32'd241592,   // rvo: at most these against a slower candidate (robot_controller.v)
  parameter [31:0]  R2Level1        = 32'd251761,
  parameter [31:0]  R2Level2        = 32'd305765,
  parameter [31:0]  R2Level3        = 32'd365009,
  parameter [31:0]  NearR2          = 32'd4194304,  // Q10.22 m^2, right-hand rule range^2
  parameter integer FreeStepsK      = 8,        // thesis: planner after K free steps
  parameter integer MaxIterations   = 80,       // selector calls per robot per step
  parameter integer RightHandRule   = 1,        // rvo only [0]
  parameter integer VMax            = 819,      // Q5.11 m/s, planner speed limit
  parameter integer GainQ8_8        = 256,      // 1/s, planner gain
  parameter integer Bias            = 2860,     // Fix16_13 rad, right-hand rule bias
  parameter integer WaitSteps       = 5,        // rvo detour (robot_controller.v)
  parameter integer DetourSteps     = 10,
  parameter integer DetourBias      = 12868,
  parameter integer MakeWay         = 0,        // rvo make way (robot_controller.v; 0: off)
  parameter [31:0]  MakeWayReachR2  = 32'd1509949,
  parameter [31:0]  MakeWayLineR2   = 32'd513802,
  parameter integer MakeWayOffset   = 410,
  parameter integer RvoTable        = 65,       // rvo candidate ROM entries
  // The scheduler's own.
  parameter integer Tolerance       = 102,      // Q5.11 m, target checker (5 cm)
  parameter integer SchedulerCycles = 2,        // accept -> controllers' start; only 2
  // Target checkers: 0, one per robot (the start at A + 2); K in 1..NMax,
  // K shared checkers taking robots g K .. g K + K - 1 in cycle g (the
  // start at A + 2 + ceil(n_robots / K), 2 K multipliers instead of 2 NMax).
  parameter integer TargetCheckers  = 0,
  // Neighbour selection (golden NeighbourSelectParams; off: every robot).
  parameter integer NbrSelect        = 0,       // 1: candidates against the k nearest only
  parameter integer NbrMaxNeighbours = 8,       // k, 1..8 (the block's slots)
  parameter integer NbrRadius        = 0,       // Q5.11 m, 0..32767
  parameter integer NbrRadiusNone    = 1,       // 1: no radius limit
  parameter integer NbrLanes         = 1,       // the block's distance lanes, 1..64 (at most NMax)
  parameter integer NbrGridBits      = 0,       // 0: all pairs; 1..6: the block's spatial grid (Lanes 1)
  // The controllers' schedule: 1 runs the path planner beside the
  // prediction (robot_controller.v Overlap; controller_schedule "overlapped").
  parameter integer CtrlOverlap      = 0
) (
  input  wire                 aclk,
  input  wire                 aresetn,  // synchronous, active low

  // The step: every robot's state in, every robot's command out.
  input  wire                 s_axis_step_tvalid,
  output wire                 s_axis_step_tready,
  input  wire [NMax*144-1:0]  s_axis_step_tdata,
  input  wire [15:0]          s_axis_step_tuser,
  input  wire                 s_axis_step_tlast,

  output wire                 m_axis_commands_tvalid,
  input  wire                 m_axis_commands_tready,
  output wire [NMax*80-1:0]   m_axis_commands_tdata,
  output wire [15:0]          m_axis_commands_tuser,
  output wire                 m_axis_commands_tlast,

  // Controller j's unit channels (robot j's slice of each).
  output wire [NMax-1:0]      m_axis_um_tvalid,
  input  wire [NMax-1:0]      m_axis_um_tready,
  output wire [NMax*`MRCA_UPDATE_UNIT_STATE_W-1:0] m_axis_um_tdata,
  output wire [NMax*16-1:0]   m_axis_um_tuser,
  output wire [NMax-1:0]      m_axis_um_tlast,
  input  wire [NMax-1:0]      s_axis_um_tvalid,
  output wire [NMax-1:0]      s_axis_um_tready,
  input  wire [NMax*`MRCA_UPDATE_UNIT_PREDICTION_W-1:0] s_axis_um_tdata,
  input  wire [NMax*16-1:0]   s_axis_um_tuser,
  input  wire [NMax-1:0]      s_axis_um_tlast,

  output wire [NMax-1:0]      m_axis_cd_tvalid,
  input  wire [NMax-1:0]      m_axis_cd_tready,
  output wire [NMax*`MRCA_COLLISION_UNIT_PAIR_W-1:0] m_axis_cd_tdata,
  output wire [NMax*16-1:0]   m_axis_cd_tuser,
  output wire [NMax-1:0]      m_axis_cd_tlast,
  input  wire [NMax-1:0]      s_axis_cd_tvalid,
  output wire [NMax-1:0]      s_axis_cd_tready,
  input  wire [NMax*`MRCA_COLLISION_UNIT_RESULT_W-1:0] s_axis_cd_tdata,
  input  wire [NMax*16-1:0]   s_axis_cd_tuser,
  input  wire [NMax-1:0]      s_axis_cd_tlast,

  output wire [NMax-1:0]      m_axis_vs_tvalid,
  input  wire [NMax-1:0]      m_axis_vs_tready,
  output wire [NMax*`MRCA_VELOCITY_SELECTOR_CANDIDATE_W-1:0] m_axis_vs_tdata,
  output wire [NMax*16-1:0]   m_axis_vs_tuser,
  output wire [NMax-1:0]      m_axis_vs_tlast,
  input  wire [NMax-1:0]      s_axis_vs_tvalid,
  output wire [NMax-1:0]      s_axis_vs_tready,
  input  wire [NMax*`MRCA_VELOCITY_SELECTOR_VELOCITY_W-1:0] s_axis_vs_tdata,
  input  wire [NMax*16-1:0]   s_axis_vs_tuser,
  input  wire [NMax-1:0]      s_axis_vs_tlast,

  output wire [NMax-1:0]      m_axis_translate_tvalid,
  input  wire [NMax-1:0]      m_axis_translate_tready,
  output wire [NMax*`MRCA_CORDIC_TRANSLATE_REQUEST_W-1:0] m_axis_translate_tdata,
  output wire [NMax*16-1:0]   m_axis_translate_tuser,
  output wire [NMax-1:0]      m_axis_translate_tlast,
  input  wire [NMax-1:0]      s_axis_translate_tvalid,
  output wire [NMax-1:0]      s_axis_translate_tready,
  input  wire [NMax*`MRCA_CORDIC_TRANSLATE_RESPONSE_W-1:0] s_axis_translate_tdata,
  input  wire [NMax*16-1:0]   s_axis_translate_tuser,
  input  wire [NMax-1:0]      s_axis_translate_tlast,

  output wire [NMax-1:0]      m_axis_rotate_tvalid,
  input  wire [NMax-1:0]      m_axis_rotate_tready,
  output wire [NMax*`MRCA_CORDIC_ROTATE_REQUEST_W-1:0] m_axis_rotate_tdata,
  output wire [NMax*16-1:0]   m_axis_rotate_tuser,
  output wire [NMax-1:0]      m_axis_rotate_tlast,
  input  wire [NMax-1:0]      s_axis_rotate_tvalid,
  output wire [NMax-1:0]      s_axis_rotate_tready,
  input  wire [NMax*`MRCA_CORDIC_ROTATE_RESPONSE_W-1:0] s_axis_rotate_tdata,
  input  wire [NMax*16-1:0]   s_axis_rotate_tuser,
  input  wire [NMax-1:0]      s_axis_rotate_tlast
);

`include "mrca_axis_fields.vh"

  generate
    if (NMax < 1 || NMax > 255) begin : g_bad_nmax
      initial begin
        $display("%%Error: scheduler: NMax must lie in 1..255 (n_robots is 8 bits)");
        $finish;
      end
    end
    if (SchedulerCycles != 2) begin : g_bad_cycles
      initial begin
        $display("%%Error: scheduler: only SchedulerCycles = 2 is implemented");
        $finish;
      end
    end
    if (TargetCheckers < 0 || TargetCheckers > NMax) begin : g_bad_checkers
      initial begin
        $display("%%Error: scheduler: TargetCheckers must lie in 0..NMax (0: one per robot)");
        $finish;
      end
    end
    if (NbrSelect != 0 && NbrSelect != 1) begin : g_bad_nbr
      initial begin
        $display("%%Error: scheduler: NbrSelect must be 0 or 1");
        $finish;
      end
    end
    if (NbrSelect != 0 && (NMax < 2 || NbrMaxNeighbours < 1 || NbrMaxNeighbours > 8 ||
                           NbrRadius < 0 || NbrRadius > 32767 ||
                           (NbrRadiusNone != 0 && NbrRadiusNone != 1))) begin : g_bad_nbr_params
      initial begin
        $display("%%Error: scheduler: neighbour selection needs NMax >= 2, NbrMaxNeighbours 1..8, NbrRadius 0..32767, NbrRadiusNone 0 or 1");
        $finish;
      end
    end
    if (Tolerance < -32768 || Tolerance > 32767) begin : g_bad_tol
      initial begin
        $display("%%Error: scheduler: Tolerance is a Q5.11 raw value (int16)");
        $finish;
      end
    end
  endgenerate

  localparam [31:0]  NMax32   = NMax;
  localparam [15:0]  NMax16   = NMax32[15:0];

  // --- FSM ------------------------------------------------------------------
  localparam [2:0] S_IDLE   = 3'd0,  // s_axis_step_tready
                   S_CHECK  = 3'd1,  // A .. A+1: differences and squares (shared checkers: G cycles)
                   S_START  = 3'd2,  // A+1 .. A+2: compare; start high
                   S_RUN    = 3'd3,  // controllers running / commands beat
                   S_REFUSE = 3'd4,  // refused step: zero commands beat
                   S_NBR    = 3'd5,  // NbrSelect: waiting for the last list
                   S_FLAGS  = 3'd6;  // shared checkers: the last group's flags are registered

  reg  [2:0]      state_q, state_d;
  reg  [7:0]      n_q;      // n_robots (valid steps only)
  reg  [NMax-1:0] exist_q;  // robot j < n_robots (all 0 when refused)
  reg  [NMax-1:0] start_q;  // one-cycle start, existing robots only
  wire [NMax-1:0] start;    // the controllers' start (start_q, or the last list)
  wire            nbr_done; // NbrSelect: the last list is taken at this edge
  wire [NMax*NMax-1:0] nbr_masks;  // robot j's neighbours at [j*NMax +: NMax]

  wire step_hs = s_axis_step_tvalid & s_axis_step_tready;
  wire cmd_hs  = m_axis_commands_tvalid & m_axis_commands_tready;
  wire refuse  = (s_axis_step_tuser == 16'd0) || (s_axis_step_tuser > NMax16);
  wire load    = (state_q == S_IDLE) & step_hs;  // take the step's states
  wire check   = (state_q == S_CHECK);           // target checker, first half
  wire check_last;                               // the check's last cycle (one per robot: its only one)
  wire start_edge;                               // start_q is registered at the end of this cycle

  wire [NMax-1:0]     exist_d;  // the slots a step of s_axis_step_tuser robots uses
  wire [NMax*144-1:0] states;   // the step's states, for every controller
  wire [NMax-1:0]     reached;  // target checker, second half

  // Per robot: its state (held for the step) and the target checker.
  genvar j;
  generate
    for (j = 0; j < NMax; j = j + 1) begin : g_check
      localparam [31:0] Slot32 = j;
      localparam [15:0] Slot   = Slot32[15:0];
      assign exist_d[j] = !refuse && (s_axis_step_tuser > Slot);

      reg [143:0] robot_q;  // the robot's 18 state bytes
      assign states[j*144 +: 144] = robot_q;

      // robot_q keeps its reset: the controllers' request TDATA shows it
      // while idle.
      always @(posedge aclk) begin
        if (!aresetn) begin
          robot_q <= 144'd0;
        end else if (load) begin
          robot_q <= s_axis_step_tdata[j*144 +: 144];
        end
      end
    end

    if (TargetCheckers == 0) begin : g_per_robot
      // One checker per robot, its only cycle at A .. A+1.
      assign check_last = check;
      assign start_edge = check;
      for (j = 0; j < NMax; j = j + 1) begin : g_robot
        // Its compare is combinational from the squares registered at
        // A + 1, so the controllers see `reached` with `start` at A + 2;
        // stable until the next step's A + 1, when the controllers are idle.
        scheduler_target_check #(.Tolerance(Tolerance)) u_check (
          .aclk(aclk), .en(check), .state(states[j*144 +: 144]), .reached(reached[j]));
      end
    end else begin : g_shared
      // K checkers. In check cycle g (edge A + 1 + g), checker c squares
      // robot g K + c; at the next edge its compare is registered into
      // reached_q. The last group's squares come at A + G (G = ceil(n /
      // K)), its flags at A + 1 + G (the end of S_FLAGS), and the start
      // (registered there too; S_START keeps the stale commands from
      // counting while the controllers have not seen it) is sampled at
      // A + 2 + G.
      localparam integer K      = TargetCheckers;
      localparam integer Groups = (NMax + K - 1) / K;
      localparam integer GBits  = (Groups > 1) ? $clog2(Groups) : 1;
      reg  [GBits-1:0] grp_q;     // the group squared this cycle
      reg  [GBits-1:0] sq_grp_q;  // the group whose squares are registered
      wire [31:0]      sq_grp32 = {{(32-GBits){1'b0}}, sq_grp_q};
      reg              sq_v_q;    // ... and they are this step's
      reg  [NMax-1:0]  reached_q;
      wire [K-1:0]     hit;       // checker c: robot sq_grp_q K + c has reached
      // The group after which every robot of the step is squared.
      wire [8:0]       n_ext  = {1'b0, n_q};
      wire [8:0]       g_end  = {{(9-GBits){1'b0}}, grp_q} + 9'd1;
      assign check_last = check && (g_end * K >= n_ext);
      always @(posedge aclk) begin
        if (!aresetn) begin
          grp_q  <= {GBits{1'b0}};
          sq_v_q <= 1'b0;
        end else begin
          sq_v_q <= check;
          if (check && !check_last) grp_q <= grp_q + 1'b1;
          else if (!check) grp_q <= {GBits{1'b0}};
        end
      end
      always @(posedge aclk) begin
        if (check) sq_grp_q <= grp_q;
      end
      genvar c;
      for (c = 0; c < K; c = c + 1) begin : g_checker
        // Robot g K + c's state: a Groups-way choice.
        reg [143:0] st;
        integer g;
        always @(*) begin
          st = 144'd0;
          for (g = 0; g < Groups; g = g + 1)
            if (g * K + c < NMax && grp_q == g[GBits-1:0]) st = states[(g * K + c) * 144 +: 144];
        end
        scheduler_target_check #(.Tolerance(Tolerance)) u_check (
          .aclk(aclk), .en(check), .state(st), .reached(hit[c]));
      end
      // Flags of robots past n_robots in the last group are written too:
      // those robots do not exist and their controllers get no start.
      integer r;
      always @(posedge aclk) begin
        if (!aresetn) begin
          reached_q <= {NMax{1'b0}};
        end else if (sq_v_q) begin
          for (r = 0; r < NMax; r = r + 1)
            if (sq_grp32 == r / K) reached_q[r] <= hit[r % K];
        end
      end
      assign reached = reached_q;
      assign start_edge = (state_q == S_FLAGS);
    end
  endgenerate

  // Next state (two-process FSM).
  always @(*) begin
    state_d = state_q;
    case (state_q)
      S_IDLE:           if (step_hs) state_d = refuse ? S_REFUSE : S_CHECK;
      S_CHECK:          if (check_last) state_d = (TargetCheckers != 0) ? S_FLAGS : S_START;
      S_FLAGS:          state_d = S_START;
      S_START:          state_d = (NbrSelect != 0) ? S_NBR : S_RUN;
      S_NBR:            if (nbr_done) state_d = S_RUN;
      S_RUN, S_REFUSE:  if (cmd_hs) state_d = S_IDLE;
      default:          state_d = S_IDLE;
    endcase
  end

  always @(posedge aclk) begin
    if (!aresetn) begin
      state_q <= S_IDLE;
      n_q     <= 8'd0;
      exist_q <= {NMax{1'b0}};
      start_q <= {NMax{1'b0}};
    end else begin
      state_q <= state_d;
      start_q <= (start_edge && NbrSelect == 0) ? exist_q : {NMax{1'b0}};
      if (state_q == S_IDLE && step_hs) begin
        n_q     <= s_axis_step_tuser[7:0];
        exist_q <= exist_d;
      end
    end
  end

  // --- neighbour selection ------------------------------------------------------
  generate
    if (NbrSelect != 0) begin : g_nbr
      localparam integer IdW = NeighbourSelectNeighboursId0W;
      localparam [31:0]  K32 = NbrMaxNeighbours;
      localparam [31:0]  Rad32 = NbrRadius;
      localparam [31:0]  None32 = NbrRadiusNone;

      // The packet: robot b's position from the registered states.
      reg        feed_q;  // beats left to send
      reg [7:0]  beat_q;  // robot of the current beat
      reg [31:0] pos;     // its x, y
      integer r;
      always @(*) begin
        pos = 32'd0;
        for (r = 0; r < NMax; r = r + 1) begin
          if (beat_q == r[7:0]) pos = states[r*144 +: 32];
        end
      end
      wire last_beat = (beat_q + 8'd1 == n_q);
      wire [NeighbourSelectRobotW-1:0] beat_data =
          ({{(NeighbourSelectRobotW-32){1'b0}}, pos}) |
          ({{(NeighbourSelectRobotW-16){1'b0}}, K32[15:0]} << NeighbourSelectRobotMaxNeighboursLsb) |
          ({{(NeighbourSelectRobotW-15){1'b0}}, Rad32[14:0]} << NeighbourSelectRobotNeighbourRadiusLsb) |
          ({{(NeighbourSelectRobotW-1){1'b0}}, None32[0]} << NeighbourSelectRobotRadiusNoneLsb);
      wire robot_ready;
      wire feed_hs = feed_q & robot_ready;

      always @(posedge aclk) begin
        if (!aresetn) begin
          feed_q <= 1'b0;
          beat_q <= 8'd0;
        end else if (load && !refuse) begin
          feed_q <= 1'b1;
          beat_q <= 8'd0;
        end else if (feed_hs) begin
          beat_q <= beat_q + 8'd1;
          if (last_beat) feed_q <= 1'b0;
        end
      end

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
        .s_axis_robot_tuser      ({8'd0, beat_q}),
        .s_axis_robot_tlast      (last_beat),
        .m_axis_neighbours_tvalid(list_valid),
        .m_axis_neighbours_tready(1'b1),
        .m_axis_neighbours_tdata (list_data),
        .m_axis_neighbours_tuser (list_user),
        .m_axis_neighbours_tlast (list_last)
      );

      // A list as a mask: the ids of its first `count` slots.
      wire [15:0] count = list_data[NeighbourSelectNeighboursCountLsb +: 16];
      reg [NMax-1:0] mask;
      integer sl;
      always @(*) begin
        mask = {NMax{1'b0}};
        for (sl = 0; sl < 8; sl = sl + 1) begin
          if (sl < count) begin
            mask = mask | ({{(NMax-1){1'b0}}, 1'b1} <<
                           list_data[NeighbourSelectNeighboursId0Lsb + sl*NeighbourSelectNeighboursId0Span +: IdW]);
          end
        end
      end
      for (j = 0; j < NMax; j = j + 1) begin : g_mask
        localparam [31:0] Slot32 = j;
        reg [NMax-1:0] mask_q;
        always @(posedge aclk) begin
          if (!aresetn) begin
            mask_q <= {NMax{1'b0}};
          end else if (list_valid && list_user == Slot32[15:0]) begin
            mask_q <= mask;
          end
        end
        assign nbr_masks[j*NMax +: NMax] = mask_q;
      end
      assign nbr_done = (state_q == S_NBR) & list_valid & list_last;
      assign start    = exist_q & {NMax{nbr_done}};
      wire unused_nbr = ^{K32[31:16], Rad32[31:15], None32[31:1], list_data, list_user, start_q};
    end else begin : g_all
      assign nbr_done  = 1'b0;
      assign start     = start_q;
      for (j = 0; j < NMax; j = j + 1) begin : g_mask
        assign nbr_masks[j*NMax +: NMax] = {NMax{1'b0}};
      end
    end
  endgenerate

  // --- controllers -------------------------------------------------------------
  wire [NMax-1:0]    pred_done;
  wire [NMax*64-1:0] pred;
  wire [NMax-1:0]    pred_overflow;
  wire [NMax-1:0]    cmd_valid;
  wire [NMax*80-1:0] cmd;

  // Slots that do not exist count as done. The controllers clear their flags
  // at start (A + 2); before that the state masks the previous step's.
  // The controllers' memory ports (Shared = 1 only; rtl/src/scheduler_shared.v).
  wire [NMax*195-1:0] mem_unused;
  wire [NMax-1:0]     claim_unused;
  wire unused_mem = ^{mem_unused, claim_unused};
  wire all_predicted = (state_q == S_RUN) & (&(pred_done | ~exist_q));
  wire all_commanded = (state_q == S_RUN) & (&(cmd_valid | ~exist_q));

  generate
    for (j = 0; j < NMax; j = j + 1) begin : g_robot
      robot_controller #(
        .NMax         (NMax),
        .Index        (j),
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
        .Overlap      (CtrlOverlap)
      ) u_ctrl (
        .aclk         (aclk),
        .aresetn      (aresetn),
        .n_robots     ({8'd0, n_q}),
        .start        (start[j]),
        .states       (states),
        .reached      (reached),
        .predicted    (pred),
        .all_predicted(all_predicted),
        .neighbours   (nbr_masks[j*NMax +: NMax]),
        .pred_done    (pred_done[j]),
        .pred         (pred[j*64 +: 64]),
        .pred_overflow(pred_overflow[j]),
        .cmd_valid    (cmd_valid[j]),
        .cmd          (cmd[j*80 +: 80]),
        // The memory ports (Shared = 0: none).
        .rd_addr      (mem_unused[j*195 +: 16]),
        .rd_state     (144'd0),
        .rd_reached   (1'b0),
        .rd_pred      (64'd0),
        .rd_nbrs      (144'd0),
        .pred_we      (mem_unused[j*195 + 16]),
        .pred_robot   (mem_unused[j*195 + 17 +: 16]),
        .pred_wdata   (mem_unused[j*195 + 33 +: 64]),
        .pred_wovf    (mem_unused[j*195 + 97]),
        .cmd_we       (mem_unused[j*195 + 98]),
        .cmd_robot    (mem_unused[j*195 + 99 +: 16]),
        .cmd_wdata    (mem_unused[j*195 + 115 +: 80]),
        .claim        (claim_unused[j]),
        .grant_robot  (16'd0),

        .m_axis_um_tvalid(m_axis_um_tvalid[j]),
        .m_axis_um_tready(m_axis_um_tready[j]),
        .m_axis_um_tdata (m_axis_um_tdata[j*UpdateUnitStateW +: UpdateUnitStateW]),
        .m_axis_um_tuser (m_axis_um_tuser[j*16 +: 16]),
        .m_axis_um_tlast (m_axis_um_tlast[j]),
        .s_axis_um_tvalid(s_axis_um_tvalid[j]),
        .s_axis_um_tready(s_axis_um_tready[j]),
        .s_axis_um_tdata (s_axis_um_tdata[j*UpdateUnitPredictionW +: UpdateUnitPredictionW]),
        .s_axis_um_tuser (s_axis_um_tuser[j*16 +: 16]),
        .s_axis_um_tlast (s_axis_um_tlast[j]),

        .m_axis_cd_tvalid(m_axis_cd_tvalid[j]),
        .m_axis_cd_tready(m_axis_cd_tready[j]),
        .m_axis_cd_tdata (m_axis_cd_tdata[j*CollisionUnitPairW +: CollisionUnitPairW]),
        .m_axis_cd_tuser (m_axis_cd_tuser[j*16 +: 16]),
        .m_axis_cd_tlast (m_axis_cd_tlast[j]),
        .s_axis_cd_tvalid(s_axis_cd_tvalid[j]),
        .s_axis_cd_tready(s_axis_cd_tready[j]),
        .s_axis_cd_tdata (s_axis_cd_tdata[j*CollisionUnitResultW +: CollisionUnitResultW]),
        .s_axis_cd_tuser (s_axis_cd_tuser[j*16 +: 16]),
        .s_axis_cd_tlast (s_axis_cd_tlast[j]),

        .m_axis_vs_tvalid(m_axis_vs_tvalid[j]),
        .m_axis_vs_tready(m_axis_vs_tready[j]),
        .m_axis_vs_tdata (m_axis_vs_tdata[j*VelocitySelectorCandidateW +: VelocitySelectorCandidateW]),
        .m_axis_vs_tuser (m_axis_vs_tuser[j*16 +: 16]),
        .m_axis_vs_tlast (m_axis_vs_tlast[j]),
        .s_axis_vs_tvalid(s_axis_vs_tvalid[j]),
        .s_axis_vs_tready(s_axis_vs_tready[j]),
        .s_axis_vs_tdata (s_axis_vs_tdata[j*VelocitySelectorVelocityW +: VelocitySelectorVelocityW]),
        .s_axis_vs_tuser (s_axis_vs_tuser[j*16 +: 16]),
        .s_axis_vs_tlast (s_axis_vs_tlast[j]),

        .m_axis_translate_tvalid(m_axis_translate_tvalid[j]),
        .m_axis_translate_tready(m_axis_translate_tready[j]),
        .m_axis_translate_tdata (m_axis_translate_tdata[j*CordicTranslateRequestW +: CordicTranslateRequestW]),
        .m_axis_translate_tuser (m_axis_translate_tuser[j*16 +: 16]),
        .m_axis_translate_tlast (m_axis_translate_tlast[j]),
        .s_axis_translate_tvalid(s_axis_translate_tvalid[j]),
        .s_axis_translate_tready(s_axis_translate_tready[j]),
        .s_axis_translate_tdata (s_axis_translate_tdata[j*CordicTranslateResponseW +: CordicTranslateResponseW]),
        .s_axis_translate_tuser (s_axis_translate_tuser[j*16 +: 16]),
        .s_axis_translate_tlast (s_axis_translate_tlast[j]),

        .m_axis_rotate_tvalid(m_axis_rotate_tvalid[j]),
        .m_axis_rotate_tready(m_axis_rotate_tready[j]),
        .m_axis_rotate_tdata (m_axis_rotate_tdata[j*CordicRotateRequestW +: CordicRotateRequestW]),
        .m_axis_rotate_tuser (m_axis_rotate_tuser[j*16 +: 16]),
        .m_axis_rotate_tlast (m_axis_rotate_tlast[j]),
        .s_axis_rotate_tvalid(s_axis_rotate_tvalid[j]),
        .s_axis_rotate_tready(s_axis_rotate_tready[j]),
        .s_axis_rotate_tdata (s_axis_rotate_tdata[j*CordicRotateResponseW +: CordicRotateResponseW]),
        .s_axis_rotate_tuser (s_axis_rotate_tuser[j*16 +: 16]),
        .s_axis_rotate_tlast (s_axis_rotate_tlast[j])
      );
    end
  endgenerate

  // --- commands beat -----------------------------------------------------------
  // Overflowed predictions of the existing robots.
  function automatic [15:0] popcount(input [NMax-1:0] v);
    integer i;
    begin
      popcount = 16'd0;
      for (i = 0; i < NMax; i = i + 1) begin
        popcount = popcount + {15'd0, v[i]};
      end
    end
  endfunction
  wire [15:0] overflows = popcount(pred_overflow & exist_q);

  generate
    for (j = 0; j < NMax; j = j + 1) begin : g_cmd
      assign m_axis_commands_tdata[j*80 +: 80] = cmd[j*80 +: 80] & {80{exist_q[j]}};
    end
  endgenerate

  assign s_axis_step_tready     = (state_q == S_IDLE);
  assign m_axis_commands_tvalid = all_commanded | (state_q == S_REFUSE);
  assign m_axis_commands_tuser  = (state_q == S_REFUSE) ? 16'hFFFF : overflows;
  assign m_axis_commands_tlast  = 1'b1;

  wire unused_in = s_axis_step_tlast;

`ifndef SYNTHESIS
  axis_checker #(.DataWidth(NMax * 80), .UserWidth(16)) u_commands_check (
    .aclk(aclk), .aresetn(aresetn), .tvalid(m_axis_commands_tvalid), .tready(m_axis_commands_tready),
    .tdata(m_axis_commands_tdata), .tuser(m_axis_commands_tuser), .tlast(m_axis_commands_tlast));
`endif
endmodule

`default_nettype wire
