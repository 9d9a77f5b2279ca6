// Velocity selector (VS, thesis 3.2.3), bit-exact with
// tlm/golden/velocity_selector.{hpp,cpp}: proposes the next candidate
// velocity. It talks AXI4-Stream to its own CORDIC cores (rtl/src/cordic.v):
//   Policy 0 (thesis): v (Q5.11) << 3 saturated to +-16384 (Fix16_14) ->
//     translate -> magnitude -= MagnitudeStep; if magnitude < MagnitudeMin:
//     magnitude = MagnitudeReset, phase -= PhaseStep; wrap phase into
//     [-pi, pi] -> rotate (magnitude, 0, phase) -> (x + 4) >>> 3 (Q5.11).
//   Policy 1 (rvo): entry `index` of the candidate ROM
//     (velocity_selector_rom.v, generated from golden::rvo_candidate_table())
//     -> rotate (speed * k / Speeds, 0, wrap(phase + offset)) -> Q5.11;
//     the stop entry gives (0, 0) without CORDIC, an index past the table
//     valid = 0.
//
// TDATA (tlm/protocol/axis_fields.cpp, fields little-end first):
//   s_axis_candidate_tdata [79:0]: [15:0] vx, [31:16] vy (Q5.11, thesis),
//     [47:32] speed (Fix16_14), [63:48] phase (Fix16_13), [79:64] index (rvo).
//   m_axis_velocity_tdata  [39:0]: [15:0] vx, [31:16] vy (Q5.11),
//     [32] overflow, [33] valid, [39:34] 0.
//   TUSER (robot id) and TLAST travel with the selection (and through the
//   CORDIC calls, as the TLM passes TUSER to its CORDIC calls).
//
// Timing (docs/rtl_velocity_selector.md): one selection at a time
// (s_axis_candidate_tready while idle and in the cycle the result transfers,
// so the next selection can start at that edge), 2 own cycles + the CORDIC
// latencies L (Iterations + 2 = 18 at the defaults; ceil(Iterations /
// RotationsPerStage) + 2 in parallel), as tlm/blocks/velocity_selector.cpp.
// A beat accepted at edge k gives m_axis_velocity_tvalid from edge
//   thesis: k + 2 L + 2 (38): the converted request waits one cycle in a
//     register (translate transfer at k + 1); the translate result, in the
//     core's output register from k + L + 1, goes through
//     subtract/compare/wrap straight into the rotate core at k + L + 2 (the
//     second own cycle);
//   rvo: k + L + 2 (20): ROM, scaling and wrap in the first cycle, the request waits
//     in a register in the second (rotate transfer at k + 2);
//     stop entry / invalid index: k + 2, no CORDIC.
// The result comes straight from the rotate core's output register (rounding
// to Q5.11 is combinational), so output back-pressure holds it there.
`default_nettype none
`include "mrca_axis_widths.vh"

module velocity_selector #(
  parameter integer Policy         = 1,      // 0 thesis, 1 rvo
  parameter integer MagnitudeStep  = 1638,   // Fix16_14, 0.1 m/s
  parameter integer MagnitudeMin   = 3277,   // Fix16_14, 0.2 m/s
  parameter integer MagnitudeReset = 16384,  // Fix16_14, 1.0 m/s
  parameter integer PhaseStep      = 6434,   // Fix16_13, pi/4
  parameter integer Speeds         = 4,      // rvo ROM: speed levels
  parameter integer Headings       = 16,     // rvo ROM: heading offsets
  parameter integer Iterations     = 16,     // CORDIC
  parameter integer GuardBits      = 13,     // CORDIC
  parameter integer Serial         = 0,      // CORDIC micro-architecture
  parameter integer RotationsPerStage = 1,   // CORDIC, parallel: micro-rotations per register stage
  parameter integer CoarseRotation   = 1,    // CORDIC
  parameter integer GainCompensation = 1     // CORDIC
) (
  input  wire        aclk,
  input  wire        aresetn,  // synchronous, active low

  input  wire        s_axis_candidate_tvalid,
  output wire        s_axis_candidate_tready,
  input  wire [`MRCA_VELOCITY_SELECTOR_CANDIDATE_W-1:0] s_axis_candidate_tdata,
  input  wire [15:0] s_axis_candidate_tuser,
  input  wire        s_axis_candidate_tlast,

  output wire        m_axis_velocity_tvalid,
  input  wire        m_axis_velocity_tready,
  output wire [`MRCA_VELOCITY_SELECTOR_VELOCITY_W-1:0]  m_axis_velocity_tdata,
  output wire [15:0] m_axis_velocity_tuser,
  output wire        m_axis_velocity_tlast
);

`include "mrca_axis_fields.vh"

  // TDATA fields (16 bits each) and the reserved bits above a beat's last field.
  localparam integer CandVx    = VelocitySelectorCandidateVxLsb;
  localparam integer CandVy    = VelocitySelectorCandidateVyLsb;
  localparam integer CandSpeed = VelocitySelectorCandidateSpeedLsb;
  localparam integer CandPhase = VelocitySelectorCandidatePhaseLsb;
  localparam integer CandIndex = VelocitySelectorCandidateIndexLsb;
  localparam integer DoutW     = CordicTranslateDoutW;
  localparam integer DoutRsvd  = CordicTranslateDoutOverflowLsb + 1;  // first reserved bit

  // The velocity beat: fields at their places, reserved bits 0.
  function automatic [VelocitySelectorVelocityW-1:0] pack_velocity;
    input [15:0] vx;
    input [15:0] vy;
    input        ovf;
    input        valid;
    begin
      pack_velocity = {VelocitySelectorVelocityW{1'b0}};
      pack_velocity[VelocitySelectorVelocityVxLsb +: 16] = vx;
      pack_velocity[VelocitySelectorVelocityVyLsb +: 16] = vy;
      pack_velocity[VelocitySelectorVelocityOverflowLsb] = ovf;
      pack_velocity[VelocitySelectorVelocityValidLsb]    = valid;
    end
  endfunction

  // A CORDIC cartesian beat.
  function automatic [CordicTranslateCartesianW-1:0] pack_cartesian;
    input [15:0] x;
    input [15:0] y;
    begin
      pack_cartesian = {CordicTranslateCartesianW{1'b0}};
      pack_cartesian[CordicTranslateCartesianXLsb +: 16] = x;
      pack_cartesian[CordicTranslateCartesianYLsb +: 16] = y;
    end
  endfunction
  generate
    if (Policy != 0 && Policy != 1) begin : g_bad_policy
      initial begin
        $display("%%Error: velocity_selector: Policy must be 0 (thesis) or 1 (rvo)");
        $finish;
      end
    end
    if (PhaseStep < 0 || PhaseStep > 51472) begin : g_bad_phase_step
      initial begin
        $display("%%Error: velocity_selector: PhaseStep must lie in [0, 2pi] (one wrap step)");
        $finish;
      end
    end
    if (Speeds < 1 || Speeds > 255) begin : g_bad_speeds
      initial begin
        $display("%%Error: velocity_selector: Speeds must lie in 1..255");
        $finish;
      end
    end
  endgenerate

  localparam signed [17:0] Pi    = 18'sd25736;  // Fix16_13
  localparam signed [17:0] TwoPi = 18'sd51472;
  localparam [31:0]        MStep32  = MagnitudeStep;
  localparam [31:0]        MMin32   = MagnitudeMin;
  localparam [31:0]        PStep32  = PhaseStep;
  localparam [31:0]        MReset32 = MagnitudeReset;
  localparam signed [17:0] MStep  = MStep32[17:0];
  localparam signed [17:0] MMin   = MMin32[17:0];
  localparam signed [17:0] PStep  = PStep32[17:0];
  localparam [15:0]        MReset = MReset32[15:0];

  // Wrap a phase sum into [-pi, pi]; one step suffices for any int16 phase
  // plus an offset in [-2pi, 2pi] that keeps |sum| < 3pi (see the doc).
  /* verilator lint_off UNUSEDSIGNAL */  // the functions keep only part of their wide temporaries
  function automatic [15:0] wrap_phase(input signed [17:0] p);
    reg signed [17:0] w;
    begin
      if (p > Pi) begin
        w = p - TwoPi;
      end else if (p < -Pi) begin
        w = p + TwoPi;
      end else begin
        w = p;
      end
      wrap_phase = w[15:0];
    end
  endfunction

  // Q5.11 -> Fix16_14: << 3, saturated to [-16384, 16384]; bit 16 = overflow.
  function automatic [16:0] to_cordic(input signed [15:0] v);
    reg signed [18:0] s;
    begin
      s = {v, 3'b000};
      if (s > 19'sd16384) begin
        to_cordic = {1'b1, 16'sd16384};
      end else if (s < -19'sd16384) begin
        to_cordic = {1'b1, -16'sd16384};
      end else begin
        to_cordic = {1'b0, s[15:0]};
      end
    end
  endfunction

  // Fix16_14 -> Q5.11: (x + 4) >>> 3, always fits.
  function automatic [15:0] from_cordic(input signed [15:0] v);
    reg signed [16:0] s;
    begin
      s = {v[15], v} + 17'sd4;
      from_cordic = {{3{s[16]}}, s[15:3]};
    end
  endfunction

  /* verilator lint_on UNUSEDSIGNAL */

  // --- FSM ------------------------------------------------------------------
  localparam [2:0] S_IDLE  = 3'd0,  // s_axis_candidate_tready
                   S_PREP  = 3'd1,  // rvo: ROM, scale, wrap -> rotate request
                   S_TREQ  = 3'd2,  // thesis: translate request presented
                   S_TWAIT = 3'd3,  // thesis: waiting for translate result
                   S_RREQ  = 3'd4,  // rotate request presented (or local result due)
                   S_RWAIT = 3'd5,  // rotate result = m_axis_velocity
                   S_LOCAL = 3'd6;  // local result (stop / invalid) = m_axis_velocity

  reg  [2:0]  state_q, state_d;
  reg  [15:0] a_q;        // thesis: x (Fix16_14); rvo: speed
  reg  [15:0] b_q;        // thesis: y (Fix16_14); rvo: phase
  reg  [15:0] index_q;    // rvo
  reg  [15:0] rot_x_q;    // rotate request: magnitude / scaled speed (Fix16_14)
  reg  [15:0] rot_ph_q;   // rotate request: phase (Fix16_13)
  reg         ovf_q;      // thesis: conversion / translate overflow so far
  reg         local_q;    // rvo: no CORDIC (stop or invalid)
  reg         hit_q;      // rvo: index inside the table
  reg  [15:0] user_q;
  reg         last_q;

  // Idle, or handing its result over in this cycle: the next selection can
  // start at the edge that transfers the last one's result (the TLM
  // selector's worker takes the next request when its response is done).
  wire out_hs = m_axis_velocity_tvalid & m_axis_velocity_tready;
  assign s_axis_candidate_tready = (state_q == S_IDLE) | out_hs;
  wire accept = s_axis_candidate_tvalid & s_axis_candidate_tready;

  // Input conversion (thesis).
  wire [16:0] cx = to_cordic(s_axis_candidate_tdata[CandVx +: 16]);
  wire [16:0] cy = to_cordic(s_axis_candidate_tdata[CandVy +: 16]);

  // Translate core (thesis only).
  wire        tr_in_ready;
  wire        tr_out_valid;
  wire [DoutW-1:0] tr_out_data;
  wire        tr_out_ready;

  // Rotate core: rvo from the request register, thesis straight from the
  // translate core's output register through subtract/compare/wrap.
  wire        rot_in_valid = (Policy == 0) ? ((state_q == S_TWAIT) & tr_out_valid)
                                           : ((state_q == S_RREQ) & ~local_q);
  wire [15:0] rot_x_d;
  wire [15:0] rot_ph_d;
  wire        rot_in_ready;
  wire        rot_ph_ready;
  wire        rot_out_valid;
  wire [DoutW-1:0] rot_out_data;
  wire        rot_out_ready = (state_q == S_RWAIT) & m_axis_velocity_tready;

  // Between translate and rotate (thesis).
  wire [15:0]        tr_mag = tr_out_data[CordicTranslateDoutMagnitudeLsb +: 16];
  wire [15:0]        tr_ph  = tr_out_data[CordicTranslateDoutPhaseLsb +: 16];
  wire signed [17:0] mag_d = $signed({{2{tr_mag[15]}}, tr_mag}) - MStep;
  wire               reset_mag = (mag_d < MMin);
  wire signed [17:0] tph_d = $signed({{2{tr_ph[15]}}, tr_ph}) -
                             (reset_mag ? PStep : 18'sd0);
  wire [15:0]        tmag_d = reset_mag ? MReset : mag_d[15:0];

  // rvo: ROM entry of index_q, speed * k / Speeds, phase + offset wrapped.
  wire [15:0]        rom_num;
  wire signed [15:0] rom_off;
  wire               rom_hit;
  wire [15:0]        rvo_x_d;
  wire signed [17:0] rph_d = $signed({{2{b_q[15]}}, b_q}) + $signed({{2{rom_off[15]}}, rom_off});

  generate
    if (Policy == 1) begin : g_rvo
      velocity_selector_rom #(.Speeds(Speeds), .Headings(Headings)) u_rom (
        .index         (index_q),
        .speed_num     (rom_num),
        .heading_offset(rom_off),
        .hit           (rom_hit)
      );
      // k <= Speeds <= 255: 9-bit signed factor, 25-bit product.
      wire signed [24:0] prod = $signed(a_q) * $signed({1'b0, rom_num[7:0]});
      if ((Speeds & (Speeds - 1)) == 0) begin : g_pow2
        localparam integer Sh = $clog2(Speeds);
        // Truncation towards zero, as C++ integer division.
        localparam [31:0]        Bias32 = Speeds - 1;
        localparam signed [24:0] Bias = Bias32[24:0];
        wire signed [24:0] biased = prod + ((prod < 25'sd0) ? Bias : 25'sd0);
        wire signed [24:0] q = biased >>> Sh;
        assign rvo_x_d = q[15:0];  // |q| <= |speed|: fits
        wire unused_q = ^q[24:16];
      end else begin : g_div
        localparam [31:0]        Div32 = Speeds;
        localparam signed [24:0] Div = Div32[24:0];
        wire signed [24:0] q = prod / Div;  // Verilog: truncates towards zero
        assign rvo_x_d = q[15:0];
        wire unused_q = ^q[24:16];
      end
      wire unused_rvo = ^{rom_num[15:8], tr_out_ready, tmag_d, tph_d, tr_in_ready, tr_out_valid, tr_out_data,
                          cx, cy, s_axis_candidate_tdata[CandVx +: 16], s_axis_candidate_tdata[CandVy +: 16]};
      assign tr_in_ready  = 1'b0;
      assign tr_out_ready = 1'b0;
      assign rot_x_d      = rot_x_q;
      assign rot_ph_d     = rot_ph_q;
      assign tr_out_valid = 1'b0;
      assign tr_out_data  = {DoutW{1'b0}};
    end else begin : g_thesis
      assign rom_num = 16'd0;
      assign rom_off = 16'sd0;
      assign rom_hit = 1'b0;
      assign rvo_x_d = 16'd0;
      assign tr_out_ready = (state_q == S_TWAIT) & rot_in_ready;
      assign rot_x_d      = tmag_d;
      assign rot_ph_d     = wrap_phase(tph_d);
      wire unused_thesis = ^{rom_num, rom_off, rom_hit, rvo_x_d, rph_d, index_q, rot_x_q, rot_ph_q, local_q,
                             tr_out_data[DoutW-1:DoutRsvd], s_axis_candidate_tdata[CandSpeed +: 16],
                             s_axis_candidate_tdata[CandPhase +: 16], s_axis_candidate_tdata[CandIndex +: 16]};
      wire [15:0] tr_out_user;
      wire        tr_out_last;
      wire        tr_ph_ready;
      cordic #(
        .Function  (0),
        .Iterations(Iterations),
        .GuardBits (GuardBits),
        .Serial    (Serial),
        .RotationsPerStage(RotationsPerStage),
    .CoarseRotation  (CoarseRotation),
    .GainCompensation(GainCompensation)
      ) u_translate (
        .aclk                   (aclk),
        .aresetn                (aresetn),
        .s_axis_cartesian_tvalid(state_q == S_TREQ),
        .s_axis_cartesian_tready(tr_in_ready),
        .s_axis_cartesian_tdata (pack_cartesian(a_q, b_q)),
        .s_axis_cartesian_tuser (user_q),
        .s_axis_cartesian_tlast (last_q),
        .s_axis_phase_tvalid    (1'b0),
        .s_axis_phase_tready    (tr_ph_ready),
        .s_axis_phase_tdata     (16'd0),
        .m_axis_dout_tvalid     (tr_out_valid),
        .m_axis_dout_tready     (tr_out_ready),
        .m_axis_dout_tdata      (tr_out_data),
        .m_axis_dout_tuser      (tr_out_user),
        .m_axis_dout_tlast      (tr_out_last)
      );
      wire unused_tr = ^{tr_out_user, tr_out_last, tr_ph_ready};
    end
  endgenerate

  wire [15:0] rot_out_user;
  wire        rot_out_last;
  cordic #(
    .Function  (1),
    .Iterations(Iterations),
    .GuardBits (GuardBits),
    .Serial    (Serial),
    .RotationsPerStage(RotationsPerStage),
    .CoarseRotation  (CoarseRotation),
    .GainCompensation(GainCompensation)
  ) u_rotate (
    .aclk                   (aclk),
    .aresetn                (aresetn),
    .s_axis_cartesian_tvalid(rot_in_valid),
    .s_axis_cartesian_tready(rot_in_ready),
    .s_axis_cartesian_tdata (pack_cartesian(rot_x_d, 16'd0)),
    .s_axis_cartesian_tuser (user_q),
    .s_axis_cartesian_tlast (last_q),
    .s_axis_phase_tvalid    (rot_in_valid),
    .s_axis_phase_tready    (rot_ph_ready),
    .s_axis_phase_tdata     (rot_ph_d),
    .m_axis_dout_tvalid     (rot_out_valid),
    .m_axis_dout_tready     (rot_out_ready),
    .m_axis_dout_tdata      (rot_out_data),
    .m_axis_dout_tuser      (rot_out_user),
    .m_axis_dout_tlast      (rot_out_last)
  );
  wire unused_rot = ^{rot_ph_ready, rot_out_user, rot_out_last, rot_out_data[DoutW-1:DoutRsvd]};

  // Next state (two-process FSM: state_d here, state_q registered below).
  always @(*) begin
    state_d = state_q;
    if (accept) begin  // from S_IDLE, or from S_RWAIT / S_LOCAL as their result transfers
      state_d = (Policy == 0) ? S_TREQ : S_PREP;
    end else begin
      case (state_q)
        S_IDLE:  state_d = S_IDLE;
        S_PREP:  state_d = S_RREQ;
        S_TREQ:  if (tr_in_ready) state_d = S_TWAIT;
        // The translate result goes straight into the rotate core (the
        // second own cycle); both handshakes happen at this edge.
        S_TWAIT: if (tr_out_valid & rot_in_ready) state_d = S_RWAIT;
        S_RREQ: begin
          if (local_q) begin
            state_d = S_LOCAL;
          end else if (rot_in_ready) begin
            state_d = S_RWAIT;
          end
        end
        S_RWAIT: if (rot_out_valid & m_axis_velocity_tready) state_d = S_IDLE;
        S_LOCAL: if (m_axis_velocity_tready) state_d = S_IDLE;
        default: state_d = S_IDLE;
      endcase
    end
  end

  // Control registers: reset. local_q selects the rotate request in S_RREQ,
  // hit_q, user_q and last_q are visible on m_axis_velocity while it is
  // idle, so they keep their reset too.
  always @(posedge aclk) begin
    if (!aresetn) begin
      state_q <= S_IDLE;
      local_q <= 1'b0;
      hit_q   <= 1'b0;
      user_q  <= 16'd0;
      last_q  <= 1'b0;
    end else begin
      state_q <= state_d;
      if (accept) begin
        user_q  <= s_axis_candidate_tuser;
        last_q  <= s_axis_candidate_tlast;
        local_q <= 1'b0;
        hit_q   <= 1'b1;
      end else if (state_q == S_PREP) begin
        hit_q   <= rom_hit;
        local_q <= ~rom_hit | (rom_num == 16'd0);
      end
    end
  end

  // Datapath registers: no reset, each is written before it is read (the
  // CORDIC request registers are read only while their TVALID is high, ovf_q
  // only in S_RWAIT).
  always @(posedge aclk) begin
    if (accept) begin
      if (Policy == 0) begin
        a_q   <= cx[15:0];
        b_q   <= cy[15:0];
        ovf_q <= cx[16] | cy[16];
      end else begin
        a_q     <= s_axis_candidate_tdata[CandSpeed +: 16];
        b_q     <= s_axis_candidate_tdata[CandPhase +: 16];
        index_q <= s_axis_candidate_tdata[CandIndex +: 16];
        ovf_q   <= 1'b0;
      end
    end else if (state_q == S_PREP) begin
      rot_x_q  <= rvo_x_d;
      rot_ph_q <= wrap_phase(rph_d);
    end else if (state_q == S_TWAIT && tr_out_valid && rot_in_ready) begin
      ovf_q <= ovf_q | tr_out_data[CordicTranslateDoutOverflowLsb];
    end
  end

  // --- output ---------------------------------------------------------------
  wire [15:0] out_vx = from_cordic(rot_out_data[CordicRotateDoutXLsb +: 16]);
  wire [15:0] out_vy = from_cordic(rot_out_data[CordicRotateDoutYLsb +: 16]);
  wire        in_rot = (state_q == S_RWAIT);
  assign m_axis_velocity_tvalid = (in_rot & rot_out_valid) | (state_q == S_LOCAL);
  assign m_axis_velocity_tdata  = in_rot ? pack_velocity(out_vx, out_vy, ovf_q | rot_out_data[CordicRotateDoutOverflowLsb], 1'b1)
                                         : pack_velocity(16'd0, 16'd0, 1'b0, hit_q);
  assign m_axis_velocity_tuser  = user_q;
  assign m_axis_velocity_tlast  = last_q;

`ifndef SYNTHESIS
  axis_checker #(.DataWidth(VelocitySelectorVelocityW), .UserWidth(16)) u_velocity_check (
    .aclk(aclk), .aresetn(aresetn), .tvalid(m_axis_velocity_tvalid), .tready(m_axis_velocity_tready),
    .tdata(m_axis_velocity_tdata), .tuser(m_axis_velocity_tuser), .tlast(m_axis_velocity_tlast)
  );
`endif
endmodule

`default_nettype wire
