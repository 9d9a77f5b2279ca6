// v / 2^Shift rounded to nearest, ties away from zero (PG105
// "Round_Pos_Neg_Inf"), bit-exact with round_shift() of tlm/golden/cordic.cpp.
// With v = h 2^Shift + f (h = v >>> Shift, 0 <= f < 2^Shift):
//   v >= 0: h + 1 if f >= 2^(Shift-1)   (half rounds up, away from zero)
//   v <  0: h + 1 if f >  2^(Shift-1)   (half stays at h, away from zero)
// so an incrementer on the high bits, no wide adder. The caller guarantees
// that h + 1 does not overflow (docs/rtl_cordic.md). Combinational.
`default_nettype none

module cordic_round #(
  parameter integer InWidth = 63,
  parameter integer Shift   = 45
) (
  input  wire signed [InWidth-1:0]       v_i,
  output wire signed [InWidth-Shift-1:0] r_o
);
  localparam integer RW = InWidth - Shift;

  generate
    if (Shift < 0 || Shift >= InWidth) begin : g_bad_shift
      initial begin
        $display("%%Error: cordic_round: Shift must lie in [0, InWidth)");
        $finish;
      end
    end
    if (Shift == 0) begin : g_none
      assign r_o = v_i;
    end else begin : g_round
      wire neg  = v_i[InWidth-1];
      wire half = v_i[Shift-1];
      wire rest;  // fraction bits below the half
      if (Shift == 1) begin : g_no_rest
        assign rest = 1'b0;
      end else begin : g_rest
        assign rest = |v_i[Shift-2:0];
      end
      wire up = half & (~neg | rest);
      assign r_o = v_i[InWidth-1:Shift] + {{(RW-1){1'b0}}, up};
    end
  endgenerate
endmodule

`default_nettype wire
