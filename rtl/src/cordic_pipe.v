// Parallel (unrolled, pipelined) CORDIC core, II 1: RotationsPerStage (R)
// micro-rotations, chained combinationally, per register stage. Stage s
// (1..S, S = ceil(Iterations / R)) holds the result of micro-rotations
// i = (s - 1) R .. min(s R, Iterations) - 1 applied to stage s - 1 (stage 0
// is the caller's input register). R = 1 is one adder per register; a
// larger R trades clock period for S fewer cycles of latency.
//
// Stall scheme (elastic, bubbles collapse): stage s may load when it is
// free, free(s) = !valid(s) | free(s + 1), with free(Iterations + 1) =
// out_ready_i, i.e. free(s) = out_ready_i | some stage s..Iterations is
// empty. A stalled stage holds its data; a stage behind a bubble still
// advances. in_ready_o = free(1) tells the caller that its stage 0
// may hand over its data at this edge.
`default_nettype none

module cordic_pipe #(
  parameter integer Function   = 0,   // 0 translate, 1 rotate
  parameter integer Iterations = 16,
  parameter integer RotationsPerStage = 1,  // 1..Iterations
  parameter integer XyWidth    = 31,
  parameter integer ZWidth     = 30,
  parameter integer SideWidth  = 17,  // side band carried along (robot id, tlast, flags)
  // atan(2^-i) * 2^(14 + GuardBits), rounded, entry i at bits [64 i +: 64]
  parameter [24*64-1:0] AtanTable = {24{64'd0}}
) (
  input  wire                      clk_i,
  input  wire                      rst_ni,       // synchronous, active low
  input  wire                      in_valid_i,
  output wire                      in_ready_o,
  input  wire signed [XyWidth-1:0] x_i,
  input  wire signed [XyWidth-1:0] y_i,
  input  wire signed [ZWidth-1:0]  z_i,
  input  wire [SideWidth-1:0]      side_i,
  output wire                      out_valid_o,
  input  wire                      out_ready_i,
  output wire signed [XyWidth-1:0] x_o,
  output wire signed [XyWidth-1:0] y_o,
  output wire signed [ZWidth-1:0]  z_o,
  output wire [SideWidth-1:0]      side_o
);
  localparam integer R = RotationsPerStage;
  localparam integer N = (Iterations + R - 1) / R;  // register stages

  // Stage s's signals at slot s of these vectors; slot 0 is the input.
  wire [(N+1)*XyWidth-1:0]   x_v;
  wire [(N+1)*XyWidth-1:0]   y_v;
  wire [(N+1)*ZWidth-1:0]    z_v;
  wire [(N+1)*SideWidth-1:0] side_v;
  wire [N:0]                 valid_v;
  wire [N:1]                 free_v;

  assign x_v[0 +: XyWidth]      = x_i;
  assign y_v[0 +: XyWidth]      = y_i;
  assign z_v[0 +: ZWidth]       = z_i;
  assign side_v[0 +: SideWidth] = side_i;
  assign valid_v[0]             = in_valid_i;

  genvar s, r;
  generate
    for (s = 1; s <= N; s = s + 1) begin : g_stage
      // Micro-rotations I0 .. I0 + RS - 1 of this stage, chained.
      localparam integer I0 = (s - 1) * R;
      localparam integer RS = (I0 + R <= Iterations) ? R : Iterations - I0;

      wire signed [(RS+1)*XyWidth-1:0] x_c;
      wire signed [(RS+1)*XyWidth-1:0] y_c;
      wire signed [(RS+1)*ZWidth-1:0]  z_c;
      assign x_c[0 +: XyWidth] = x_v[(s-1)*XyWidth +: XyWidth];
      assign y_c[0 +: XyWidth] = y_v[(s-1)*XyWidth +: XyWidth];
      assign z_c[0 +: ZWidth]  = z_v[(s-1)*ZWidth +: ZWidth];

      for (r = 0; r < RS; r = r + 1) begin : g_rot
        localparam integer I = I0 + r;  // micro-rotation index
        localparam [63:0] A64 = AtanTable[I*64 +: 64];
        localparam [ZWidth-1:0] A = A64[ZWidth-1:0];
        wire signed [XyWidth-1:0] x_p = x_c[r*XyWidth +: XyWidth];
        wire signed [XyWidth-1:0] y_p = y_c[r*XyWidth +: XyWidth];
        wire signed [ZWidth-1:0]  z_p = z_c[r*ZWidth +: ZWidth];
        wire signed [XyWidth-1:0] x_r;
        wire signed [XyWidth-1:0] y_r;
        wire signed [ZWidth-1:0]  z_r;

        cordic_micro #(
          .Function(Function),
          .XyWidth (XyWidth),
          .ZWidth  (ZWidth)
        ) u_micro (
          .x_i (x_p),
          .y_i (y_p),
          .z_i (z_p),
          .dx_i(y_p >>> I),
          .dy_i(x_p >>> I),
          .a_i (A),
          .x_o (x_r),
          .y_o (y_r),
          .z_o (z_r)
        );
        assign x_c[(r+1)*XyWidth +: XyWidth] = x_r;
        assign y_c[(r+1)*XyWidth +: XyWidth] = y_r;
        assign z_c[(r+1)*ZWidth +: ZWidth]   = z_r;
      end

      wire signed [XyWidth-1:0] x_d = x_c[RS*XyWidth +: XyWidth];
      wire signed [XyWidth-1:0] y_d = y_c[RS*XyWidth +: XyWidth];
      wire signed [ZWidth-1:0]  z_d = z_c[RS*ZWidth +: ZWidth];

      reg                      valid_q;
      reg signed [XyWidth-1:0] x_q;
      reg signed [XyWidth-1:0] y_q;
      reg signed [ZWidth-1:0]  z_q;
      reg [SideWidth-1:0]      side_q;

      assign free_v[s] = out_ready_i | ~(&valid_v[N:s]);

      always @(posedge clk_i) begin
        if (!rst_ni) begin
          valid_q <= 1'b0;
          x_q     <= {XyWidth{1'b0}};
          y_q     <= {XyWidth{1'b0}};
          z_q     <= {ZWidth{1'b0}};
          side_q  <= {SideWidth{1'b0}};
        end else if (free_v[s]) begin
          valid_q <= valid_v[s-1];
          if (valid_v[s-1]) begin
            x_q    <= x_d;
            y_q    <= y_d;
            z_q    <= z_d;
            side_q <= side_v[(s-1)*SideWidth +: SideWidth];
          end
        end
      end

      assign valid_v[s]                   = valid_q;
      assign x_v[s*XyWidth +: XyWidth]    = x_q;
      assign y_v[s*XyWidth +: XyWidth]    = y_q;
      assign z_v[s*ZWidth +: ZWidth]      = z_q;
      assign side_v[s*SideWidth +: SideWidth] = side_q;
    end
  endgenerate

  assign in_ready_o  = free_v[1];
  assign out_valid_o = valid_v[N];
  assign x_o         = x_v[N*XyWidth +: XyWidth];
  assign y_o         = y_v[N*XyWidth +: XyWidth];
  assign z_o         = z_v[N*ZWidth +: ZWidth];
  assign side_o      = side_v[N*SideWidth +: SideWidth];
endmodule

`default_nettype wire
