// Collision unit (CD, thesis 3.2.2): velocity-obstacle test of one robot
// pair, bit-exact with tlm/golden/collision_unit.cpp:
//
//   a = x1 - x2, b = y1 - y2, c = vx1 - vx2, d = vy1 - vy2      (17 bits)
//   r_sq = a^2 + b^2, vab_sq = c^2 + d^2, dot = a c + b d       (34/34/35)
//   dot_sq = dot^2, lhs = r_sq vab_sq - dot_sq, rhs = vab_sq r2 (68/68/66)
//   in_cone = lhs < rhs, overlap = r_sq < r2, approaching = dot < 0,
//   within_horizon = -dot * 256 <= TauQ8_8 * vab_sq
//   collision = Policy 0 (thesis): in_cone | overlap
//               Policy 1 (rvo):    approaching & (overlap | (in_cone & within_horizon))
//
// Every value is exact for any int16 input. Two facts keep the multipliers
// at 34x34 bits: |dot| <= 2 * 65535^2 < 2^33 fits 34 signed bits (the 35-bit
// field is the spec's safe width), and r_sq, vab_sq < 2^33.
//
// Two micro-architectures (docs/rtl_collision_unit.md has the cycle tables):
//   Pipelined = 0: iterative, two shared 34x34 signed multipliers,
//                  latency 10, II 10 (the thesis' unit);
//   Pipelined = 1: a pipeline of Stages (3..6, default 6) registers,
//                  latency Stages, II 1; fewer stages chain more work
//                  between two registers (the same values).
// Latency L: an input beat accepted at rising edge k gives an output beat
// whose TVALID is high from edge k+L on, unless the output is stalled.
//
// Ports are AXI4-Stream in PG105 naming. TDATA packing follows
// tlm/protocol/axis_fields.cpp (fields little-end first, byte aligned,
// signed fields sign-extended into their pad, unsigned ones zero-extended):
//   s_axis_pair_tdata   [15:0] x1, [31:16] y1, [47:32] vx1, [63:48] vy1,
//                       [79:64] x2, [95:80] y2, [111:96] vx2, [127:112] vy2,
//                       [159:128] r2 (unsigned Q10.22)
//   m_axis_result_tdata [39:0] r_sq, [79:40] vab_sq, [119:80] dot (signed),
//                       [191:120] dot_sq, [263:192] lhs, [335:264] rhs,
//                       [336] in_cone, [337] overlap, [338] approaching,
//                       [339] within_horizon, [340] collision, [343:341] 0
// TUSER (robot id) and TLAST travel with their beat to the output.
//
// Flow control: a beat moves into a register when that register is empty or
// is itself being emptied in the same cycle. The output register is emptied
// when m_axis_result_tready is high, so s_axis_pair_tready depends
// combinationally on m_axis_result_tready (never on any TVALID); a stalled
// output holds TVALID, TDATA, TUSER and TLAST stable until it is taken.
// That control, TUSER/TLAST and the output register are axis_unit_pipe's,
// shared with update_unit; this module is the datapath.
// Reset: synchronous, active low, on axis_unit_pipe's control (valids,
// counter) and output register (m_axis_*_tdata is visible, and compared,
// before the first beat); the datapath registers here have none: each is
// written before it is read.
`default_nettype none
`include "mrca_axis_widths.vh"

module collision_unit #(
  parameter integer Pipelined = 0,     // 0: iterative (10/10), 1: pipelined (Stages/1)
  parameter integer Stages    = 6,     // pipelined: register stages = latency, 3..6
  parameter integer Policy    = 1,     // 0: thesis, 1: rvo (the default, as in golden)
  parameter integer TauQ8_8   = 1024,  // rvo horizon, unsigned Q8.8 s (4 s)
  parameter integer OutSlice  = 0      // 1: register slice, cuts m_tready -> s_tready (axis_unit_pipe.v)
) (
  input  wire         aclk,
  input  wire         aresetn,

  input  wire         s_axis_pair_tvalid,
  output wire         s_axis_pair_tready,
  input  wire [`MRCA_COLLISION_UNIT_PAIR_W-1:0]   s_axis_pair_tdata,
  input  wire [15:0]  s_axis_pair_tuser,
  input  wire         s_axis_pair_tlast,

  output wire         m_axis_result_tvalid,
  input  wire         m_axis_result_tready,
  output wire [`MRCA_COLLISION_UNIT_RESULT_W-1:0] m_axis_result_tdata,
  output wire [15:0]  m_axis_result_tuser,
  output wire         m_axis_result_tlast
);

`include "mrca_axis_fields.vh"

  localparam [15:0] Tau = TauQ8_8[15:0];

  // The decision under the configured policy.
  function automatic decide;
    input in_cone, overlap, approaching, in_horizon;
    begin
      if (Policy == 0) begin
        decide = in_cone | overlap;
      end else begin
        decide = approaching & (overlap | (in_cone & in_horizon));
      end
    end
  endfunction

  // diff17: differences of two int16 fields of the input beat (17 bits, exact).
`include "mrca_fixed_functions.vh"

  // The result beat: fields at their places, pads extended.
  function automatic [CollisionUnitResultW-1:0] pack_result;
    input [33:0] r_sq;
    input [33:0] vab_sq;
    input [34:0] dot;
    input [67:0] dot_sq;
    input [67:0] lhs;
    input [65:0] rhs;
    input [4:0]  flags;  // {collision, within, approaching, overlap, in_cone}
    begin
      pack_result = {CollisionUnitResultW{1'b0}};
      pack_result[CollisionUnitResultRSqLsb +: CollisionUnitResultRSqSpan] =
          {{(CollisionUnitResultRSqSpan - CollisionUnitResultRSqW){1'b0}}, r_sq};
      pack_result[CollisionUnitResultVabSqLsb +: CollisionUnitResultVabSqSpan] =
          {{(CollisionUnitResultVabSqSpan - CollisionUnitResultVabSqW){1'b0}}, vab_sq};
      pack_result[CollisionUnitResultDotLsb +: CollisionUnitResultDotSpan] =
          {{(CollisionUnitResultDotSpan - CollisionUnitResultDotW){dot[34]}}, dot};
      pack_result[CollisionUnitResultDotSqLsb +: CollisionUnitResultDotSqSpan] =
          {{(CollisionUnitResultDotSqSpan - CollisionUnitResultDotSqW){1'b0}}, dot_sq};
      pack_result[CollisionUnitResultLhsLsb +: CollisionUnitResultLhsSpan] =
          {{(CollisionUnitResultLhsSpan - CollisionUnitResultLhsW){1'b0}}, lhs};
      pack_result[CollisionUnitResultRhsLsb +: CollisionUnitResultRhsSpan] =
          {{(CollisionUnitResultRhsSpan - CollisionUnitResultRhsW){1'b0}}, rhs};
      pack_result[CollisionUnitResultInConeLsb]        = flags[0];
      pack_result[CollisionUnitResultOverlapLsb]       = flags[1];
      pack_result[CollisionUnitResultApproachingLsb]   = flags[2];
      pack_result[CollisionUnitResultWithinHorizonLsb] = flags[3];
      pack_result[CollisionUnitResultCollisionLsb]     = flags[4];
    end
  endfunction

  // Handshake, schedule / stage valids, TUSER/TLAST and the output register.
  localparam integer Latency = (Pipelined == 0) ? CollisionUnitIterativeLatency : Stages;
  wire [Latency-1:0] load;  // pipelined: a beat enters stage s (0: accepted)
  wire [3:0]         cnt;   // iterative: cycle of the schedule, 0 idle
  wire [CollisionUnitResultW-1:0] out_data_d;

  axis_unit_pipe #(
    .Pipelined(Pipelined),
    .Latency  (Latency),
    .DataWidth(CollisionUnitResultW),
    .UserWidth(16),
    .OutSlice (OutSlice)
  ) u_pipe (
    .aclk    (aclk),
    .aresetn (aresetn),
    .s_tvalid(s_axis_pair_tvalid),
    .s_tready(s_axis_pair_tready),
    .s_tuser (s_axis_pair_tuser),
    .s_tlast (s_axis_pair_tlast),
    .load    (load),
    .cnt     (cnt),
    .result  (out_data_d),
    .m_tvalid(m_axis_result_tvalid),
    .m_tready(m_axis_result_tready),
    .m_tdata (m_axis_result_tdata),
    .m_tuser (m_axis_result_tuser),
    .m_tlast (m_axis_result_tlast)
  );

  // Each micro-architecture uses only its own part of the control.
  wire unused_ctrl = ^{load, cnt};

  if (Pipelined == 0) begin : g_iterative
    // ---------------------------------------------------------------------
    // Iterative: the differences are registered at acceptance, then a cycle
    // counter (1..10) steps two shared 34x34 signed multipliers (registered
    // products p0, p1) and one shared adder p0 + p1 through:
    //   c1  p0 = a*a,           p1 = b*b
    //   c2  p0 = c*c,           p1 = d*d,          r_sq   = p0 + p1
    //   c3  p0 = a*c,           p1 = b*d,          vab_sq = p0 + p1, overlap
    //   c4  p0 = r_sq*vab_sq,   p1 = vab_sq*r2,    dot    = p0 + p1
    //   c5  p0 = dot*dot,       p1 = vab_sq*tau,   lhs = p0, rhs = p1, approaching
    //   c6  dot_sq = p0, lhs = lhs - p0, within_horizon from p1
    //   c7  in_cone = lhs < rhs
    //   c8, c9  idle: the schedule needs 7 of the 10 cycles of the contract
    //   c10 result -> output register (waits here while it is full)
    // ---------------------------------------------------------------------
    wire accept = load[0];

    // Input fields.
    wire [15:0] in_x1  = s_axis_pair_tdata[CollisionUnitPairX1Lsb +: 16];
    wire [15:0] in_y1  = s_axis_pair_tdata[CollisionUnitPairY1Lsb +: 16];
    wire [15:0] in_vx1 = s_axis_pair_tdata[CollisionUnitPairVx1Lsb +: 16];
    wire [15:0] in_vy1 = s_axis_pair_tdata[CollisionUnitPairVy1Lsb +: 16];
    wire [15:0] in_x2  = s_axis_pair_tdata[CollisionUnitPairX2Lsb +: 16];
    wire [15:0] in_y2  = s_axis_pair_tdata[CollisionUnitPairY2Lsb +: 16];
    wire [15:0] in_vx2 = s_axis_pair_tdata[CollisionUnitPairVx2Lsb +: 16];
    wire [15:0] in_vy2 = s_axis_pair_tdata[CollisionUnitPairVy2Lsb +: 16];
    wire [31:0] in_r2  = s_axis_pair_tdata[CollisionUnitPairR2Lsb +: 32];

    reg signed [16:0] a_q, b_q, c_q, d_q;
    reg        [31:0] r2_q;
    reg signed [67:0] p0_q, p1_q;
    reg        [33:0] r_sq_q, vab_sq_q;
    reg signed [34:0] dot_q;
    reg        [67:0] dot_sq_q, lhs_q;
    reg        [65:0] rhs_q;
    reg               in_cone_q, overlap_q, approaching_q, within_q;

    // Operand selection of the two multipliers.
    reg signed [33:0] m0_x, m0_y, m1_x, m1_y;
    always @(*) begin
      case (cnt)
        4'd1: begin
          m0_x = {{17{a_q[16]}}, a_q};
          m0_y = {{17{a_q[16]}}, a_q};
          m1_x = {{17{b_q[16]}}, b_q};
          m1_y = {{17{b_q[16]}}, b_q};
        end
        4'd2: begin
          m0_x = {{17{c_q[16]}}, c_q};
          m0_y = {{17{c_q[16]}}, c_q};
          m1_x = {{17{d_q[16]}}, d_q};
          m1_y = {{17{d_q[16]}}, d_q};
        end
        4'd3: begin
          m0_x = {{17{a_q[16]}}, a_q};
          m0_y = {{17{c_q[16]}}, c_q};
          m1_x = {{17{b_q[16]}}, b_q};
          m1_y = {{17{d_q[16]}}, d_q};
        end
        4'd4: begin
          m0_x = r_sq_q;
          m0_y = vab_sq_q;
          m1_x = vab_sq_q;
          m1_y = {2'd0, r2_q};
        end
        default: begin
          m0_x = dot_q[33:0];
          m0_y = dot_q[33:0];
          m1_x = vab_sq_q;
          m1_y = {18'd0, Tau};
        end
      endcase
    end
    wire signed [67:0] m0_p = m0_x * m0_y;
    wire signed [67:0] m1_p = m1_x * m1_y;

    // The shared adder: the sum of two 17x17 products (exact in 35 bits).
    wire signed [34:0] p_sum = {p0_q[33], p0_q[33:0]} + {p1_q[33], p1_q[33:0]};
    // -dot * 256 <= tau * vab_sq (p1 in c6), both exact in 68 bits.
    wire signed [34:0] neg_dot = -dot_q;
    wire signed [67:0] neg_dot_256 = {{25{neg_dot[34]}}, neg_dot, 8'd0};

    always @(posedge aclk) begin
      if (accept) begin
        a_q  <= diff17(in_x1, in_x2);
        b_q  <= diff17(in_y1, in_y2);
        c_q  <= diff17(in_vx1, in_vx2);
        d_q  <= diff17(in_vy1, in_vy2);
        r2_q <= in_r2;
      end else begin
        if (cnt >= 4'd1 && cnt <= 4'd5) begin
          p0_q <= m0_p;
          p1_q <= m1_p;
        end
        case (cnt)
          4'd2: begin
            r_sq_q <= p_sum[33:0];
          end
          4'd3: begin
            vab_sq_q  <= p_sum[33:0];
            overlap_q <= r_sq_q < {2'd0, r2_q};
          end
          4'd4: begin
            dot_q <= p_sum;
          end
          4'd5: begin
            lhs_q         <= p0_q;
            rhs_q         <= p1_q[65:0];
            approaching_q <= dot_q[34];
          end
          4'd6: begin
            dot_sq_q <= p0_q;
            lhs_q    <= lhs_q - p0_q;
            within_q <= neg_dot_256 <= p1_q;
          end
          4'd7: begin
            in_cone_q <= lhs_q < {2'd0, rhs_q};
          end
          default: begin
          end
        endcase
      end
    end

    assign out_data_d = pack_result(r_sq_q, vab_sq_q, dot_q, dot_sq_q, lhs_q, rhs_q,
                                    {decide(in_cone_q, overlap_q, approaching_q, within_q),
                                     within_q, approaching_q, overlap_q, in_cone_q});

  end else begin : g_pipelined
    // ---------------------------------------------------------------------
    // Pipelined: Stages registers in front of the output register; a stage
    // loads when it is empty or is being emptied (bubbles collapse; the unit
    // stalls only when every stage is full). The work, in order:
    //   A  a, b, c, d                                  (four 17-bit subtracts)
    //   B  a^2, b^2, c^2, d^2, a c, b d                (six 17x17)
    //   C  r_sq, vab_sq, dot                           (three adds)
    //   D  r_sq vab_sq, dot^2, vab_sq r2, tau vab_sq;  overlap, approaching
    //   E  lhs = r_sq vab_sq - dot^2, within_horizon
    //   out: in_cone = lhs < rhs, collision
    // Stages 6: the raw beat, then A..E each registered. Fewer stages chain
    // work between two registers (a longer combinational path, one cycle
    // less each): 5 computes A as the beat is accepted, 4 also adds C to B's
    // products, 3 also does E in front of the output register.
    // ---------------------------------------------------------------------
    localparam integer HasRaw = (Stages >= 6) ? 1 : 0;
    localparam integer HasB   = (Stages >= 5) ? 1 : 0;
    localparam integer HasE   = (Stages >= 4) ? 1 : 0;
    // load[] index of each register (0: the beat is accepted into it).
    localparam integer LoadA = HasRaw;
    localparam integer LoadB = LoadA + 1;
    localparam integer LoadC = LoadA + 1 + HasB;
    localparam integer LoadD = LoadC + 1;
    localparam integer LoadE = LoadD + 1;

    if (Stages < 3 || Stages > 6) begin : g_bad_stages
      initial begin
        $display("%%Error: collision_unit: Stages must lie in 3..6");
        $finish;
      end
    end

    // The raw beat: registered (Stages 6) or the input itself.
    wire [CollisionUnitPairW-1:0] raw;
    if (HasRaw != 0) begin : g_raw
      reg [CollisionUnitPairW-1:0] raw_q;
      always @(posedge aclk) begin
        if (load[0]) begin
          raw_q <= s_axis_pair_tdata;
        end
      end
      assign raw = raw_q;
    end else begin : g_raw_in
      assign raw = s_axis_pair_tdata;
    end

    // A: differences (always registered).
    reg signed [16:0] a_q, b_q, c_q, d_q;
    reg        [31:0] a_r2_q;
    always @(posedge aclk) begin
      if (load[LoadA]) begin
        a_q    <= diff17(raw[CollisionUnitPairX1Lsb +: 16], raw[CollisionUnitPairX2Lsb +: 16]);
        b_q    <= diff17(raw[CollisionUnitPairY1Lsb +: 16], raw[CollisionUnitPairY2Lsb +: 16]);
        c_q    <= diff17(raw[CollisionUnitPairVx1Lsb +: 16], raw[CollisionUnitPairVx2Lsb +: 16]);
        d_q    <= diff17(raw[CollisionUnitPairVy1Lsb +: 16], raw[CollisionUnitPairVy2Lsb +: 16]);
        a_r2_q <= raw[CollisionUnitPairR2Lsb +: 32];
      end
    end

    // B: products of the differences (each fits 34 bits signed), registered
    // when Stages >= 5.
    wire signed [33:0] aa_d = a_q * a_q;
    wire signed [33:0] bb_d = b_q * b_q;
    wire signed [33:0] cc_d = c_q * c_q;
    wire signed [33:0] dd_d = d_q * d_q;
    wire signed [33:0] ac_d = a_q * c_q;
    wire signed [33:0] bd_d = b_q * d_q;
    wire signed [33:0] aa, bb, cc, dd, ac, bd;
    wire        [31:0] b_r2;
    if (HasB != 0) begin : g_b
      reg signed [33:0] aa_q, bb_q, cc_q, dd_q, ac_q, bd_q;
      reg        [31:0] r2_q;
      always @(posedge aclk) begin
        if (load[LoadB]) begin
          aa_q <= aa_d;
          bb_q <= bb_d;
          cc_q <= cc_d;
          dd_q <= dd_d;
          ac_q <= ac_d;
          bd_q <= bd_d;
          r2_q <= a_r2_q;
        end
      end
      assign {aa, bb, cc, dd, ac, bd, b_r2} = {aa_q, bb_q, cc_q, dd_q, ac_q, bd_q, r2_q};
    end else begin : g_b_comb
      assign {aa, bb, cc, dd, ac, bd, b_r2} = {aa_d, bb_d, cc_d, dd_d, ac_d, bd_d, a_r2_q};
    end

    // C: sums (exact: squares < 2^32, |a c| < 2^32), always registered.
    reg        [33:0] c_r_sq_q, c_vab_sq_q;
    reg signed [34:0] c_dot_q;
    reg        [31:0] c_r2_q;
    always @(posedge aclk) begin
      if (load[LoadC]) begin
        c_r_sq_q   <= aa + bb;
        c_vab_sq_q <= cc + dd;
        c_dot_q    <= {ac[33], ac} + {bd[33], bd};
        c_r2_q     <= b_r2;
      end
    end

    // D: wide products on 34-bit signed operands (all values fit) and two
    // flags, always registered.
    wire signed [33:0] c_rs = $signed(c_r_sq_q);
    wire signed [33:0] c_vs = $signed(c_vab_sq_q);
    wire signed [33:0] c_dt = c_dot_q[33:0];
    reg        [33:0] d_r_sq_q, d_vab_sq_q;
    reg signed [34:0] d_dot_q;
    reg        [67:0] d_rsv_q, d_dot_sq_q;
    reg        [65:0] d_rhs_q;
    reg        [49:0] d_tv_q;
    reg               d_overlap_q, d_approaching_q;
    always @(posedge aclk) begin
      if (load[LoadD]) begin
        d_r_sq_q        <= c_r_sq_q;
        d_vab_sq_q      <= c_vab_sq_q;
        d_dot_q         <= c_dot_q;
        d_rsv_q         <= c_rs * c_vs;
        d_dot_sq_q      <= c_dt * c_dt;
        d_rhs_q         <= c_vab_sq_q * c_r2_q;
        d_tv_q          <= c_vab_sq_q * Tau;
        d_overlap_q     <= c_r_sq_q < {2'd0, c_r2_q};
        d_approaching_q <= c_dot_q[34];
      end
    end

    // E: lhs and -dot * 256 <= tau * vab_sq, registered when Stages >= 4.
    wire signed [34:0] neg_dot = -d_dot_q;
    wire signed [50:0] neg_dot_256 = {{8{neg_dot[34]}}, neg_dot, 8'd0};
    wire        [67:0] lhs_d = d_rsv_q - d_dot_sq_q;
    wire               within_d = neg_dot_256 <= $signed({1'b0, d_tv_q});
    wire        [33:0] e_r_sq, e_vab_sq;
    wire signed [34:0] e_dot;
    wire        [67:0] e_dot_sq, e_lhs;
    wire        [65:0] e_rhs;
    wire               e_overlap, e_approaching, e_within;
    if (HasE != 0) begin : g_e
      reg        [33:0] r_sq_q, vab_sq_q;
      reg signed [34:0] dot_q;
      reg        [67:0] dot_sq_q, lhs_q;
      reg        [65:0] rhs_q;
      reg               overlap_q, approaching_q, within_q;
      always @(posedge aclk) begin
        if (load[LoadE]) begin
          r_sq_q        <= d_r_sq_q;
          vab_sq_q      <= d_vab_sq_q;
          dot_q         <= d_dot_q;
          dot_sq_q      <= d_dot_sq_q;
          lhs_q         <= lhs_d;
          rhs_q         <= d_rhs_q;
          overlap_q     <= d_overlap_q;
          approaching_q <= d_approaching_q;
          within_q      <= within_d;
        end
      end
      assign {e_r_sq, e_vab_sq, e_dot, e_dot_sq, e_lhs, e_rhs, e_overlap, e_approaching, e_within} =
             {r_sq_q, vab_sq_q, dot_q, dot_sq_q, lhs_q, rhs_q, overlap_q, approaching_q, within_q};
    end else begin : g_e_comb
      assign {e_r_sq, e_vab_sq, e_dot, e_dot_sq, e_lhs, e_rhs, e_overlap, e_approaching, e_within} =
             {d_r_sq_q, d_vab_sq_q, d_dot_q, d_dot_sq_q, lhs_d, d_rhs_q, d_overlap_q, d_approaching_q, within_d};
    end

    // -> out.
    wire in_cone = e_lhs < {2'd0, e_rhs};
    assign out_data_d = pack_result(e_r_sq, e_vab_sq, e_dot, e_dot_sq, e_lhs, e_rhs,
                                    {decide(in_cone, e_overlap, e_approaching, e_within),
                                     e_within, e_approaching, e_overlap, in_cone});
  end

endmodule

`default_nettype wire
