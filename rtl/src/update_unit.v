// Update unit (UM, thesis 3.2.1): predicts a robot's state t ahead under
// constant acceleration, bit-exact with tlm/golden/update_unit.cpp:
//
//   at = (a * t) >>> f
//   v' = sat16(v + at)
//   r' = sat16(r + ((v * t) >>> f) + (((at >>> 1) * t) >>> f))
//   overflow = any of the four results saturated
//
// with f = TFracBits and every shift arithmetic (floor). x/y/v/a are Q5.11,
// t is unsigned with TFracBits fractional bits. Intermediates are exact
// (at most 48 bits); only the four results saturate.
//
// Two micro-architectures (docs/rtl_update_unit.md has the cycle tables):
//   Pipelined = 0: iterative, two shared 17x17 signed multipliers (one per
//                  axis), latency 8, II 8 (the thesis' unit);
//   Pipelined = 1: a 4-stage pipeline, latency 4, II 1.
// Latency L: an input beat accepted at rising edge k gives an output beat
// whose TVALID is high from edge k+L on, unless the output is stalled.
//
// Ports are AXI4-Stream in PG105 naming. TDATA packing follows
// tlm/protocol/axis_fields.cpp (fields little-end first, byte aligned):
//   s_axis_state_tdata      [15:0] x, [31:16] y, [47:32] vx, [63:48] vy,
//                           [79:64] ax, [95:80] ay, [111:96] t (unsigned)
//   m_axis_prediction_tdata [15:0] xnew, [31:16] ynew, [47:32] vxnew,
//                           [63:48] vynew, [64] overflow, [71:65] reserved 0
// TUSER (robot id) and TLAST travel with their beat to the output.
//
// Flow control: a beat moves into a register when that register is empty or
// is itself being emptied in the same cycle. The output register is emptied
// when m_axis_prediction_tready is high, so s_axis_state_tready depends
// combinationally on m_axis_prediction_tready (never on any TVALID); a stalled
// output holds TVALID, TDATA, TUSER and TLAST stable until it is taken.
// That control, TUSER/TLAST and the output register are axis_unit_pipe's,
// shared with collision_unit; this module is the datapath.
// Reset: synchronous, active low, on axis_unit_pipe's control (valids,
// counter) and output register (m_axis_*_tdata is visible, and compared,
// before the first beat); the datapath registers here have none: each is
// written before it is read.
`default_nettype none
`include "mrca_axis_widths.vh"

module update_unit #(
  parameter integer Pipelined = 0,  // 0: iterative (8/8), 1: pipelined (4/1)
  parameter integer TFracBits = 0,  // fractional bits of t, 0..16
  parameter integer OutSlice  = 0   // 1: register slice, cuts m_tready -> s_tready (axis_unit_pipe.v)
) (
  input  wire         aclk,
  input  wire         aresetn,

  input  wire         s_axis_state_tvalid,
  output wire         s_axis_state_tready,
  input  wire [`MRCA_UPDATE_UNIT_STATE_W-1:0]      s_axis_state_tdata,
  input  wire [15:0]  s_axis_state_tuser,
  input  wire         s_axis_state_tlast,

  output wire         m_axis_prediction_tvalid,
  input  wire         m_axis_prediction_tready,
  output wire [`MRCA_UPDATE_UNIT_PREDICTION_W-1:0] m_axis_prediction_tdata,
  output wire [15:0]  m_axis_prediction_tuser,
  output wire         m_axis_prediction_tlast
);

`include "mrca_axis_fields.vh"

  // The prediction beat: fields at their places, reserved bits 0.
  function automatic [UpdateUnitPredictionW-1:0] pack_prediction;
    input [31:0] pos;  // {y', x'}
    input [31:0] vel;  // {vy', vx'}
    input        ovf;
    begin
      pack_prediction = {UpdateUnitPredictionW{1'b0}};
      pack_prediction[UpdateUnitPredictionXnewLsb +: 16]  = pos[15:0];
      pack_prediction[UpdateUnitPredictionYnewLsb +: 16]  = pos[31:16];
      pack_prediction[UpdateUnitPredictionVxnewLsb +: 16] = vel[15:0];
      pack_prediction[UpdateUnitPredictionVynewLsb +: 16] = vel[31:16];
      pack_prediction[UpdateUnitPredictionOverflowLsb]    = ovf;
    end
  endfunction

  // Saturate an exact 48-bit result into int16: {saturated, value}. It fits
  // when bits 47..15 are all copies of the sign.
  function automatic [16:0] sat16;
    input [47:0] v;
    begin
      if (!v[47] && (|v[46:15])) begin
        sat16 = {1'b1, 16'h7fff};
      end else if (v[47] && !(&v[46:15])) begin
        sat16 = {1'b1, 16'h8000};
      end else begin
        sat16 = {1'b0, v[15:0]};
      end
    end
  endfunction

  // Handshake, schedule / stage valids, TUSER/TLAST and the output register.
  localparam integer Latency = (Pipelined == 0) ? UpdateUnitIterativeLatency : UpdateUnitPipelinedLatency;
  wire [Latency-1:0] load;  // pipelined: a beat enters stage s (0: accepted)
  wire [3:0]         cnt;   // iterative: cycle of the schedule, 0 idle
  wire [UpdateUnitPredictionW-1:0] out_data_d;

  axis_unit_pipe #(
    .Pipelined(Pipelined),
    .Latency  (Latency),
    .DataWidth(UpdateUnitPredictionW),
    .UserWidth(16),
    .OutSlice (OutSlice)
  ) u_pipe (
    .aclk    (aclk),
    .aresetn (aresetn),
    .s_tvalid(s_axis_state_tvalid),
    .s_tready(s_axis_state_tready),
    .s_tuser (s_axis_state_tuser),
    .s_tlast (s_axis_state_tlast),
    .load    (load),
    .cnt     (cnt),
    .result  (out_data_d),
    .m_tvalid(m_axis_prediction_tvalid),
    .m_tready(m_axis_prediction_tready),
    .m_tdata (m_axis_prediction_tdata),
    .m_tuser (m_axis_prediction_tuser),
    .m_tlast (m_axis_prediction_tlast)
  );

  // Each micro-architecture uses only its own part of the control.
  wire unused_ctrl = ^{load, cnt};

  if (Pipelined == 0) begin : g_iterative
    // ---------------------------------------------------------------------
    // Iterative: a cycle counter (1..8) steps both lanes through the
    // schedule below. Lane i (0 = x, 1 = y) owns one 17x17 signed
    // multiplier, opnd_q * t_q, with a registered product p_q; its operand
    // register is reloaded every cycle. h = at >>> 1 is split into
    // h_lo = h[15:0] (unsigned) and h_hi = h[30:16] (signed) so that the
    // 31-bit by 16-bit product also goes through the 17x17 multiplier:
    //   accept  opnd = a,   acc = r,  vsum = v
    //   c1      p = a*t,    opnd = v
    //   c2      p = v*t,    at = p >>> f, vsum += at, opnd = h_lo, hhi = h_hi
    //   c3      p = h_lo*t, acc += p >>> f                (v t)
    //   c4      p = h_hi*t, acc += p >> f                 (h_lo t, unsigned)
    //   c5                  acc += p << (16 - f)          (h_hi t)
    //   c6, c7  idle: the schedule needs 6 of the 8 cycles of the contract
    //   c8      saturate acc and vsum into the output register (waits here
    //           while the output register is full)
    // Splitting the shift is exact for f <= 16: ((H << 16) + L) >>> f =
    // (H << (16 - f)) + (L >> f) because H << 16 is a multiple of 2^f.
    // ---------------------------------------------------------------------
    reg [15:0] t_q;
    wire accept = load[0];

    always @(posedge aclk) begin
      if (accept) begin
        t_q <= s_axis_state_tdata[UpdateUnitStateTLsb +: 16];
      end
    end

    wire signed [16:0] t17 = $signed({1'b0, t_q});
    wire [1:0]  lane_ovf;
    wire [31:0] lane_pos;   // {y', x'}
    wire [31:0] lane_vel;   // {vy', vx'}

    genvar i;
    for (i = 0; i < 2; i = i + 1) begin : g_lane
      localparam integer RLsb = (i == 0) ? UpdateUnitStateXLsb : UpdateUnitStateYLsb;
      localparam integer VLsb = (i == 0) ? UpdateUnitStateVxLsb : UpdateUnitStateVyLsb;
      localparam integer ALsb = (i == 0) ? UpdateUnitStateAxLsb : UpdateUnitStateAyLsb;
      wire signed [15:0] in_r = s_axis_state_tdata[RLsb +: 16];
      wire signed [15:0] in_v = s_axis_state_tdata[VLsb +: 16];
      wire signed [15:0] in_a = s_axis_state_tdata[ALsb +: 16];

      reg signed [16:0] opnd_q;  // multiplier operand
      reg signed [33:0] p_q;     // multiplier product
      reg signed [14:0] hhi_q;   // h_hi = at[31:17]
      reg signed [32:0] vsum_q;  // v, then v + at
      reg signed [47:0] acc_q;   // r, then r + v t + ((at >>> 1) t) >>> f

      wire signed [33:0] mul_p = opnd_q * t17;
      wire signed [33:0] p_asr = p_q >>> TFracBits;        // c2: at, c3: v t
      wire        [31:0] lo_shr = p_q[31:0] >> TFracBits;  // c4: (h_lo t) >> f
      wire signed [46:0] hi_shl = $signed({p_q[30:0], 16'd0}) >>> TFracBits;  // c5

      reg signed [47:0] acc_add;
      always @(*) begin
        case (cnt)
          4'd3:    acc_add = {{14{p_asr[33]}}, p_asr};
          4'd4:    acc_add = {16'd0, lo_shr};
          default: acc_add = {hi_shl[46], hi_shl};
        endcase
      end

      always @(posedge aclk) begin
        if (accept) begin
          opnd_q <= {in_a[15], in_a};
          vsum_q <= {{17{in_v[15]}}, in_v};
          acc_q  <= {{32{in_r[15]}}, in_r};
        end else begin
          if (cnt >= 4'd1 && cnt <= 4'd4) p_q <= mul_p;
          case (cnt)
            4'd1: begin
              opnd_q <= {vsum_q[15], vsum_q[15:0]};
            end
            4'd2: begin
              vsum_q <= vsum_q + {p_asr[32], p_asr[31:0]};
              opnd_q <= {1'b0, p_asr[16:1]};
              hhi_q  <= p_asr[31:17];
            end
            4'd3: begin
              opnd_q <= {{2{hhi_q[14]}}, hhi_q};
              acc_q  <= acc_q + acc_add;
            end
            4'd4, 4'd5: begin
              acc_q <= acc_q + acc_add;
            end
            default: begin
            end
          endcase
        end
      end

      wire [16:0] rsat = sat16(acc_q);
      wire [16:0] vsat = sat16({{15{vsum_q[32]}}, vsum_q});
      assign lane_pos[16 * i +: 16] = rsat[15:0];
      assign lane_vel[16 * i +: 16] = vsat[15:0];
      assign lane_ovf[i] = rsat[16] | vsat[16];
    end

    assign out_data_d = pack_prediction(lane_pos, lane_vel, |lane_ovf);

  end else begin : g_pipelined
    // ---------------------------------------------------------------------
    // Pipelined: an input register (s0) and three stages in front of the
    // output register; a stage loads when it is empty or is being emptied
    // (bubbles collapse; the unit stalls only when every stage is full).
    //   s0 -> s1: at = (a*t) >>> f, vt = (v*t) >>> f
    //   s1 -> s2: hp = (at >>> 1) * t, vsum = v + at, pos = r + vt
    //   s2 -> s3: pos = pos + (hp >>> f)
    //   s3 -> out: saturate
    // ---------------------------------------------------------------------
    // Stage 0 is the input register; t rides on to s1 (load[s]: a beat
    // enters stage s).
    reg [UpdateUnitStateW-1:0] s0_data_q;
    reg [15:0]  s1_t_q;
    wire [15:0] s0_t = s0_data_q[UpdateUnitStateTLsb +: 16];
    always @(posedge aclk) begin
      if (load[0]) s0_data_q <= s_axis_state_tdata;
      if (load[1]) s1_t_q <= s0_t;
    end

    wire [1:0]  lane_ovf;
    wire [31:0] lane_pos;
    wire [31:0] lane_vel;

    genvar i;
    for (i = 0; i < 2; i = i + 1) begin : g_lane
      localparam integer RLsb = (i == 0) ? UpdateUnitStateXLsb : UpdateUnitStateYLsb;
      localparam integer VLsb = (i == 0) ? UpdateUnitStateVxLsb : UpdateUnitStateVyLsb;
      localparam integer ALsb = (i == 0) ? UpdateUnitStateAxLsb : UpdateUnitStateAyLsb;
      wire signed [15:0] r = s0_data_q[RLsb +: 16];
      wire signed [15:0] v = s0_data_q[VLsb +: 16];
      wire signed [15:0] a = s0_data_q[ALsb +: 16];
      wire signed [16:0] t17 = $signed({1'b0, s0_t});

      // s0 -> s1
      wire signed [33:0] at_p = $signed({a[15], a}) * t17;
      wire signed [33:0] vt_p = $signed({v[15], v}) * t17;
      wire signed [33:0] at_asr = at_p >>> TFracBits;
      wire signed [33:0] vt_asr = vt_p >>> TFracBits;
      reg signed [31:0] s1_at_q, s1_vt_q;
      reg signed [15:0] s1_r_q, s1_v_q;

      // s1 -> s2
      wire signed [30:0] h = s1_at_q[31:1];
      wire signed [47:0] hp = h * $signed({1'b0, s1_t_q});
      reg signed [46:0] s2_hp_q;
      reg signed [32:0] s2_vsum_q;
      reg signed [32:0] s2_pos_q;

      // s2 -> s3
      wire signed [46:0] half = s2_hp_q >>> TFracBits;
      reg signed [47:0] s3_pos_q;
      reg signed [32:0] s3_vsum_q;

      // s3 -> out
      wire [16:0] rsat = sat16(s3_pos_q);
      wire [16:0] vsat = sat16({{15{s3_vsum_q[32]}}, s3_vsum_q});

      always @(posedge aclk) begin
        if (load[1]) begin
          s1_at_q <= at_asr[31:0];
          s1_vt_q <= vt_asr[31:0];
          s1_r_q  <= r;
          s1_v_q  <= v;
        end
        if (load[2]) begin
          s2_hp_q   <= hp[46:0];
          s2_vsum_q <= {{17{s1_v_q[15]}}, s1_v_q} + {s1_at_q[31], s1_at_q};
          s2_pos_q  <= {{17{s1_r_q[15]}}, s1_r_q} + {s1_vt_q[31], s1_vt_q};
        end
        if (load[3]) begin
          s3_pos_q  <= {{15{s2_pos_q[32]}}, s2_pos_q} + {half[46], half};
          s3_vsum_q <= s2_vsum_q;
        end
      end

      assign lane_pos[16 * i +: 16] = rsat[15:0];
      assign lane_vel[16 * i +: 16] = vsat[15:0];
      assign lane_ovf[i] = rsat[16] | vsat[16];

      // Provable copies of the sign bit (the products fit fewer bits).
      wire unused_lane = ^{at_asr[33:32], vt_asr[33:32], hp[47]};
    end

    assign out_data_d = pack_prediction(lane_pos, lane_vel, |lane_ovf);
  end

endmodule

`default_nettype wire
