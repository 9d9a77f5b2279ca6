// One target checker of the scheduler (golden::target_reached: |target -
// position| <= Tolerance, exact integers), for the robot whose 18 state
// bytes are on `state`: dx = tx - x, dy = ty - y (17 bits) and their
// squares (65535^2 < 2^32) are registered at the edges where `en` is high;
// `reached` = (dx^2 + dy^2 <= Tolerance^2), combinational from those
// registers. rtl/src/scheduler.v holds one per robot, or K shared ones fed
// a group of robots a cycle. The squares are not reset: they are read only
// after a step's check.
`default_nettype none

module scheduler_target_check #(
  parameter integer Tolerance = 102  // Q5.11 m (5 cm)
) (
  input  wire         aclk,
  input  wire         en,
  input  wire [143:0] state,
  output wire         reached
);
  // Tolerance^2 <= 2^30: 34 bits hold it and any dx^2 + dy^2 (< 2^33).
  localparam integer TolSqInt = Tolerance * Tolerance;
  localparam [33:0]  TolSq    = {2'b00, TolSqInt[31:0]};

  wire signed [15:0] x  = state[0   +: 16];
  wire signed [15:0] y  = state[16  +: 16];
  wire signed [15:0] tx = state[96  +: 16];
  wire signed [15:0] ty = state[112 +: 16];
  wire signed [16:0] dx = {tx[15], tx} - {x[15], x};
  wire signed [16:0] dy = {ty[15], ty} - {y[15], y};
  wire signed [33:0] px = dx * dx;  // >= 0, < 2^32
  wire signed [33:0] py = dy * dy;
  wire unused = ^{state[143:128], state[95:32], px[33:32], py[33:32]};

  reg [31:0] sqx_q, sqy_q;
  always @(posedge aclk) begin
    if (en) begin
      sqx_q <= px[31:0];
      sqy_q <= py[31:0];
    end
  end
  wire [33:0] sum = {2'b00, sqx_q} + {2'b00, sqy_q};
  assign reached = (sum <= TolSq);
endmodule

`default_nettype wire
