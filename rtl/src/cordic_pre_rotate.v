// Pre-stage of the rotate CORDIC, combinational, bit-exact with
// tlm/golden/cordic.cpp:
//   1. X = x << GuardBits, Y = y << GuardBits, Z = phase << (GuardBits + 1)
//      (Z has F = 14 + GuardBits fractional bits of radians);
//   2. phase wrap: raw phase > kPiRaw: Z -= 2pi; < -kPiRaw: Z += 2pi;
//   3. with CoarseRotation, rotation by a multiple of pi/2 (exact swaps and
//      negations of X/Y) leaving |Z| <= pi/4:
//        Z > 3pi/4: by +pi    Z > pi/4: by +pi/2
//        Z < -3pi/4: by -pi   Z < -pi/4: by -pi/2
// The angle constants come from the top (rounded to nearest at F bits). The
// ZWidth-bit sums are exact modulo 2^ZWidth and every true result fits, so
// a constant wider than ZWidth (2 pi) may be used truncated.
`default_nettype none

module cordic_pre_rotate #(
  parameter integer CoarseRotation = 1,
  parameter integer GuardBits      = 13,
  parameter integer XyWidth        = 31,  // >= 17 + GuardBits
  parameter integer ZWidth         = 30,  // >= 17 + GuardBits
  // Angles * 2^(14 + GuardBits), rounded to nearest (defaults: GuardBits 13).
  parameter [63:0]  QuarterPi      = 64'd105414357,
  parameter [63:0]  HalfPi         = 64'd210828714,
  parameter [63:0]  ThreeQuarterPi = 64'd316243071,
  parameter [63:0]  Pi             = 64'd421657428,
  parameter [63:0]  TwoPi          = 64'd843314857
) (
  input  wire signed [15:0]        x_i,
  input  wire signed [15:0]        y_i,
  input  wire signed [15:0]        phase_i,
  output wire signed [XyWidth-1:0] x_o,
  output wire signed [XyWidth-1:0] y_o,
  output wire signed [ZWidth-1:0]  z_o
);
  localparam signed [15:0] PiRaw = 16'sd25736;  // fixed::kPiRaw

  localparam [ZWidth-1:0] Q1    = QuarterPi[ZWidth-1:0];
  localparam [ZWidth-1:0] Q3    = ThreeQuarterPi[ZWidth-1:0];
  localparam [ZWidth-1:0] NegQ1 = ~Q1 + 1'b1;
  localparam [ZWidth-1:0] NegQ3 = ~Q3 + 1'b1;
  localparam [ZWidth-1:0] HP    = HalfPi[ZWidth-1:0];
  localparam [ZWidth-1:0] P     = Pi[ZWidth-1:0];
  localparam [ZWidth-1:0] TP    = TwoPi[ZWidth-1:0];

  wire signed [XyWidth-1:0] x_s = {{(XyWidth-16){x_i[15]}}, x_i} <<< GuardBits;
  wire signed [XyWidth-1:0] y_s = {{(XyWidth-16){y_i[15]}}, y_i} <<< GuardBits;
  wire signed [ZWidth-1:0]  z_s = {{(ZWidth-16){phase_i[15]}}, phase_i} <<< (GuardBits + 1);

  // 2. wrap by 2 pi
  wire wrap_dn = phase_i > PiRaw;
  wire wrap_up = phase_i < -PiRaw;
  wire [ZWidth-1:0] z_w = wrap_dn ? z_s - TP : (wrap_up ? z_s + TP : z_s);

  // 3. coarse rotation
  generate
    if (CoarseRotation != 0) begin : g_coarse
      wire gt_q3 = $signed(z_w) > $signed(Q3);
      wire gt_q1 = $signed(z_w) > $signed(Q1);
      wire lt_q3 = $signed(z_w) < $signed(NegQ3);
      wire lt_q1 = $signed(z_w) < $signed(NegQ1);
      wire by_pi_pos = gt_q3;
      wire by_hp_pos = ~gt_q3 & gt_q1;
      wire by_pi_neg = ~gt_q1 & lt_q3;
      wire by_hp_neg = ~gt_q1 & ~lt_q3 & lt_q1;
      wire by_pi     = by_pi_pos | by_pi_neg;

      assign x_o = by_pi ? -x_s : (by_hp_pos ? -y_s : (by_hp_neg ? y_s : x_s));
      assign y_o = by_pi ? -y_s : (by_hp_pos ? x_s : (by_hp_neg ? -x_s : y_s));
      assign z_o = by_pi_pos ? z_w - P :
                   by_hp_pos ? z_w - HP :
                   by_pi_neg ? z_w + P :
                   by_hp_neg ? z_w + HP : z_w;
    end else begin : g_plain
      assign x_o = x_s;
      assign y_o = y_s;
      assign z_o = z_w;
    end
  endgenerate
endmodule

`default_nettype wire
