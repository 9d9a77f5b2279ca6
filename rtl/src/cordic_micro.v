// One CORDIC micro-rotation (combinational), bit-exact with
// tlm/golden/cordic.cpp. The caller supplies the shifted operands
// dx = y >>> i and dy = x >>> i (a constant shift in the pipelined core, a
// barrel shifter in the word-serial one) and a = atan(2^-i) at the Z scale.
//
// Direction ("ccw", counter-clockwise): translate (vectoring) rotates towards
// the +x axis, ccw when y < 0; rotate drives z to zero, ccw when z >= 0.
//   ccw: x -= dx, y += dy, z -= a
//   cw:  x += dx, y -= dy, z += a
// Widths are sized by the caller so that no sum can overflow (docs/rtl_cordic.md).
`default_nettype none

module cordic_micro #(
  parameter integer Function = 0,  // 0 translate, 1 rotate
  parameter integer XyWidth  = 31,
  parameter integer ZWidth   = 30
) (
  input  wire signed [XyWidth-1:0] x_i,
  input  wire signed [XyWidth-1:0] y_i,
  input  wire signed [ZWidth-1:0]  z_i,
  input  wire signed [XyWidth-1:0] dx_i,
  input  wire signed [XyWidth-1:0] dy_i,
  input  wire signed [ZWidth-1:0]  a_i,
  output wire signed [XyWidth-1:0] x_o,
  output wire signed [XyWidth-1:0] y_o,
  output wire signed [ZWidth-1:0]  z_o
);
  wire ccw = (Function == 0) ? y_i[XyWidth-1] : ~z_i[ZWidth-1];

  // One adder per register: a - b = a + ~b + 1 (the inversion folds into
  // the LUT in front of the carry chain, the +1 is the carry-in).
  wire cw = ~ccw;
  assign x_o = x_i + (dx_i ^ {XyWidth{ccw}}) + {{(XyWidth-1){1'b0}}, ccw};
  assign y_o = y_i + (dy_i ^ {XyWidth{cw}})  + {{(XyWidth-1){1'b0}}, cw};
  assign z_o = z_i + (a_i  ^ {ZWidth{ccw}})  + {{(ZWidth-1){1'b0}}, ccw};
endmodule

`default_nettype wire
