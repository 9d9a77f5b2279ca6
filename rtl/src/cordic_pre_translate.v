// Pre-stage of the translate (vectoring) CORDIC, combinational: scales the
// Fix16_14 inputs to the internal X/Y registers (GuardBits more fractional
// bits, exact) and, with CoarseRotation, reflects the vector into the first
// quadrant (x = |x|, y = |y|) as tlm/golden/cordic.cpp does.
//
// The golden model undoes the reflection on the accumulated angle S after the
// micro-rotations: x < 0: S = pi - S, then y < 0: S = -S. Here the angle
// register starts at z = -pi instead when x < 0, so it ends at S - pi, and
// cordic_phase_post negates the rounded phase when exactly one of x, y was
// negative (flip_o): round(pi - S) = -round(S - pi), round(-S) = -round(S)
// because the rounding is symmetric. Bit-exact, and it saves the wide
// subtract and negate after the pipeline. zero_o flags the (0, 0) input,
// whose phase is defined as 0.
`default_nettype none

module cordic_pre_translate #(
  parameter integer CoarseRotation = 1,
  parameter integer GuardBits      = 13,
  parameter integer XyWidth        = 31,            // 18 + GuardBits
  parameter integer ZWidth         = 30,            // 17 + GuardBits
  parameter [63:0]  Pi             = 64'd421657428  // pi * 2^(14 + GuardBits), rounded
) (
  input  wire signed [15:0]        x_i,
  input  wire signed [15:0]        y_i,
  output wire signed [XyWidth-1:0] x_o,
  output wire signed [XyWidth-1:0] y_o,
  output wire signed [ZWidth-1:0]  z_o,
  output wire                      flip_o,
  output wire                      zero_o
);
  localparam [ZWidth-1:0] P    = Pi[ZWidth-1:0];
  localparam [ZWidth-1:0] NegP = ~P + 1'b1;

  wire signed [XyWidth-1:0] x_s = {{(XyWidth-16){x_i[15]}}, x_i} <<< GuardBits;
  wire signed [XyWidth-1:0] y_s = {{(XyWidth-16){y_i[15]}}, y_i} <<< GuardBits;

  wire neg_x = (CoarseRotation != 0) && x_i[15];
  wire neg_y = (CoarseRotation != 0) && y_i[15];

  assign x_o    = neg_x ? -x_s : x_s;
  assign y_o    = neg_y ? -y_s : y_s;
  assign z_o    = neg_x ? NegP : {ZWidth{1'b0}};
  assign flip_o = neg_x ^ neg_y;
  assign zero_o = (x_i == 16'sd0) && (y_i == 16'sd0);
endmodule

`default_nettype wire
