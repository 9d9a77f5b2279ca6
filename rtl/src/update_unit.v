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
// Two micro-architectures (docs/rtl_update_collision.md has the cycle tables):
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
// Reset: synchronous, active low, clears every register.
module update_unit #(
  parameter integer Pipelined = 0,  // 0: iterative (8/8), 1: pipelined (4/1)
  parameter integer TFracBits = 0   // fractional bits of t, 0..16
) (
  input  wire         aclk,
  input  wire         aresetn,

  input  wire         s_axis_state_tvalid,
  output wire         s_axis_state_tready,
  input  wire [111:0] s_axis_state_tdata,
  input  wire [15:0]  s_axis_state_tuser,
  input  wire         s_axis_state_tlast,

  output wire         m_axis_prediction_tvalid,
  input  wire         m_axis_prediction_tready,
  output wire [71:0]  m_axis_prediction_tdata,
  output wire [15:0]  m_axis_prediction_tuser,
  output wire         m_axis_prediction_tlast
);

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

  // The output register, common to both micro-architectures.
  reg        out_valid_q;
  reg [71:0] out_data_q;
  reg [15:0] out_user_q;
  reg        out_last_q;
  wire       out_en = !out_valid_q || m_axis_prediction_tready;  // may load
  wire       out_load;    // a result enters the output register
  wire [71:0] out_data_d;
  wire [15:0] out_user_d;
  wire        out_last_d;

  always @(posedge aclk) begin
    if (!aresetn) begin
      out_valid_q <= 1'b0;
      out_data_q  <= 72'd0;
      out_user_q  <= 16'd0;
      out_last_q  <= 1'b0;
    end else if (out_en) begin
      out_valid_q <= out_load;
      if (out_load) begin
        out_data_q <= out_data_d;
        out_user_q <= out_user_d;
        out_last_q <= out_last_d;
      end
    end
  end

  assign m_axis_prediction_tvalid = out_valid_q;
  assign m_axis_prediction_tdata  = out_data_q;
  assign m_axis_prediction_tuser  = out_user_q;
  assign m_axis_prediction_tlast  = out_last_q;

  if (Pipelined == 0) begin : gen_iterative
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
    localparam [3:0] LastCycle = 4'd8;

    reg [3:0]  cnt_q;  // 0: idle, 1..8: cycle of the schedule
    reg [15:0] t_q;
    reg [15:0] user_q;
    reg        last_q;

    wire done = (cnt_q == LastCycle) && out_en;
    assign s_axis_state_tready = (cnt_q == 4'd0) || done;
    wire accept = s_axis_state_tvalid && s_axis_state_tready;

    always @(posedge aclk) begin
      if (!aresetn) begin
        cnt_q  <= 4'd0;
        t_q    <= 16'd0;
        user_q <= 16'd0;
        last_q <= 1'b0;
      end else begin
        if (accept) begin
          cnt_q  <= 4'd1;
          t_q    <= s_axis_state_tdata[111:96];
          user_q <= s_axis_state_tuser;
          last_q <= s_axis_state_tlast;
        end else if (done) begin
          cnt_q <= 4'd0;
        end else if (cnt_q != 4'd0 && cnt_q != LastCycle) begin
          cnt_q <= cnt_q + 4'd1;
        end
      end
    end

    wire signed [16:0] t17 = $signed({1'b0, t_q});
    wire [1:0]  lane_ovf;
    wire [31:0] lane_pos;   // {y', x'}
    wire [31:0] lane_vel;   // {vy', vx'}

    genvar i;
    for (i = 0; i < 2; i = i + 1) begin : gen_lane
      wire signed [15:0] in_r = s_axis_state_tdata[16 * i +: 16];
      wire signed [15:0] in_v = s_axis_state_tdata[32 + 16 * i +: 16];
      wire signed [15:0] in_a = s_axis_state_tdata[64 + 16 * i +: 16];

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
        case (cnt_q)
          4'd3:    acc_add = {{14{p_asr[33]}}, p_asr};
          4'd4:    acc_add = {16'd0, lo_shr};
          default: acc_add = {hi_shl[46], hi_shl};
        endcase
      end

      always @(posedge aclk) begin
        if (!aresetn) begin
          opnd_q <= 17'sd0;
          p_q    <= 34'sd0;
          hhi_q  <= 15'sd0;
          vsum_q <= 33'sd0;
          acc_q  <= 48'sd0;
        end else if (accept) begin
          opnd_q <= {in_a[15], in_a};
          vsum_q <= {{17{in_v[15]}}, in_v};
          acc_q  <= {{32{in_r[15]}}, in_r};
        end else begin
          if (cnt_q >= 4'd1 && cnt_q <= 4'd4) p_q <= mul_p;
          case (cnt_q)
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

    assign out_load   = done;
    assign out_data_d = {7'd0, |lane_ovf, lane_vel, lane_pos};
    assign out_user_d = user_q;
    assign out_last_d = last_q;

  end else begin : gen_pipelined
    // ---------------------------------------------------------------------
    // Pipelined: an input register (s0) and three stages in front of the
    // output register; a stage loads when it is empty or is being emptied
    // (bubbles collapse; the unit stalls only when every stage is full).
    //   s0 -> s1: at = (a*t) >>> f, vt = (v*t) >>> f
    //   s1 -> s2: hp = (at >>> 1) * t, vsum = v + at, pos = r + vt
    //   s2 -> s3: pos = pos + (hp >>> f)
    //   s3 -> out: saturate
    // ---------------------------------------------------------------------
    reg s0_valid_q, s1_valid_q, s2_valid_q, s3_valid_q;
    wire s3_en = !s3_valid_q || out_en;
    wire s2_en = !s2_valid_q || s3_en;
    wire s1_en = !s1_valid_q || s2_en;
    wire s0_en = !s0_valid_q || s1_en;
    assign s_axis_state_tready = s0_en;

    always @(posedge aclk) begin
      if (!aresetn) begin
        s0_valid_q <= 1'b0;
        s1_valid_q <= 1'b0;
        s2_valid_q <= 1'b0;
        s3_valid_q <= 1'b0;
      end else begin
        if (s0_en) s0_valid_q <= s_axis_state_tvalid;
        if (s1_en) s1_valid_q <= s0_valid_q;
        if (s2_en) s2_valid_q <= s1_valid_q;
        if (s3_en) s3_valid_q <= s2_valid_q;
      end
    end

    // Stage 0: the input register.
    reg [111:0] s0_data_q;
    reg [15:0]  s0_user_q;
    reg         s0_last_q;
    always @(posedge aclk) begin
      if (!aresetn) begin
        s0_data_q <= 112'd0;
        s0_user_q <= 16'd0;
        s0_last_q <= 1'b0;
      end else if (s0_en && s_axis_state_tvalid) begin
        s0_data_q <= s_axis_state_tdata;
        s0_user_q <= s_axis_state_tuser;
        s0_last_q <= s_axis_state_tlast;
      end
    end
    wire [15:0] s0_t = s0_data_q[111:96];

    reg [15:0] s1_t_q, s1_user_q, s2_user_q, s3_user_q;
    reg        s1_last_q, s2_last_q, s3_last_q;
    always @(posedge aclk) begin
      if (!aresetn) begin
        s1_t_q    <= 16'd0;
        s1_user_q <= 16'd0;
        s2_user_q <= 16'd0;
        s3_user_q <= 16'd0;
        s1_last_q <= 1'b0;
        s2_last_q <= 1'b0;
        s3_last_q <= 1'b0;
      end else begin
        if (s1_en && s0_valid_q) begin
          s1_t_q    <= s0_t;
          s1_user_q <= s0_user_q;
          s1_last_q <= s0_last_q;
        end
        if (s2_en && s1_valid_q) begin
          s2_user_q <= s1_user_q;
          s2_last_q <= s1_last_q;
        end
        if (s3_en && s2_valid_q) begin
          s3_user_q <= s2_user_q;
          s3_last_q <= s2_last_q;
        end
      end
    end

    wire [1:0]  lane_ovf;
    wire [31:0] lane_pos;
    wire [31:0] lane_vel;

    genvar i;
    for (i = 0; i < 2; i = i + 1) begin : gen_lane
      wire signed [15:0] r = s0_data_q[16 * i +: 16];
      wire signed [15:0] v = s0_data_q[32 + 16 * i +: 16];
      wire signed [15:0] a = s0_data_q[64 + 16 * i +: 16];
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
        if (!aresetn) begin
          s1_at_q   <= 32'sd0;
          s1_vt_q   <= 32'sd0;
          s1_r_q    <= 16'sd0;
          s1_v_q    <= 16'sd0;
          s2_hp_q   <= 47'sd0;
          s2_vsum_q <= 33'sd0;
          s2_pos_q  <= 33'sd0;
          s3_pos_q  <= 48'sd0;
          s3_vsum_q <= 33'sd0;
        end else begin
          if (s1_en && s0_valid_q) begin
            s1_at_q <= at_asr[31:0];
            s1_vt_q <= vt_asr[31:0];
            s1_r_q  <= r;
            s1_v_q  <= v;
          end
          if (s2_en && s1_valid_q) begin
            s2_hp_q   <= hp[46:0];
            s2_vsum_q <= {{17{s1_v_q[15]}}, s1_v_q} + {s1_at_q[31], s1_at_q};
            s2_pos_q  <= {{17{s1_r_q[15]}}, s1_r_q} + {s1_vt_q[31], s1_vt_q};
          end
          if (s3_en && s2_valid_q) begin
            s3_pos_q  <= {{15{s2_pos_q[32]}}, s2_pos_q} + {half[46], half};
            s3_vsum_q <= s2_vsum_q;
          end
        end
      end

      assign lane_pos[16 * i +: 16] = rsat[15:0];
      assign lane_vel[16 * i +: 16] = vsat[15:0];
      assign lane_ovf[i] = rsat[16] | vsat[16];

      // Provable copies of the sign bit (the products fit fewer bits).
      wire unused_lane = ^{at_asr[33:32], vt_asr[33:32], hp[47]};
    end

    assign out_load   = s3_valid_q;
    assign out_data_d = {7'd0, |lane_ovf, lane_vel, lane_pos};
    assign out_user_d = s3_user_q;
    assign out_last_d = s3_last_q;
  end

endmodule
