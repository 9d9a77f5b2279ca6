// Post-stage of the translate phase, combinational, bit-exact with
// tlm/golden/cordic.cpp: round the angle register to Fix16_13 (GuardBits + 1
// bits, ties away from zero), negate it when the first-quadrant reflection
// flipped its sign (see cordic_pre_translate), clamp to [-kPiRaw, kPiRaw]
// (the range convention, not an overflow). The (0, 0) input gives phase 0.
// The angle register ends in (-4, 4) rad, so the rounded value fits 16 bits
// and its negation cannot overflow.
`default_nettype none

module cordic_phase_post #(
  parameter integer GuardBits = 13,
  parameter integer ZWidth    = 30   // 17 + GuardBits
) (
  input  wire signed [ZWidth-1:0] z_i,
  input  wire                     flip_i,
  input  wire                     zero_i,
  output wire signed [15:0]       phase_o
);
  localparam signed [15:0] PiRaw    = 16'sd25736;  // fixed::kPiRaw
  localparam signed [15:0] NegPiRaw = -16'sd25736;

  wire signed [15:0] r;
  cordic_round #(
    .InWidth(ZWidth),
    .Shift  (GuardBits + 1)
  ) u_round (
    .v_i(z_i),
    .r_o(r)
  );

  wire signed [15:0] s = flip_i ? -r : r;
  wire signed [15:0] c = (s > PiRaw) ? PiRaw : ((s < NegPiRaw) ? NegPiRaw : s);
  assign phase_o = zero_i ? 16'sd0 : c;
endmodule

`default_nettype wire
