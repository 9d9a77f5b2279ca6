// Word-serial CORDIC core: one micro-rotation datapath (a pair of barrel
// shifters, three adders and an atan ROM) used Iterations times per
// operation, II = Iterations.
//
// The iteration register holds an operation and the count c of the
// micro-rotations done on it. Micro-rotation 0 is applied while loading from
// the caller's stage-0 register (c = 1 after the load edge), micro-rotation c
// on each following edge; at c = Iterations the result is done and is offered
// on out_*. A done result leaves when out_ready_i is high; the next operation
// may load at that same edge (in_ready_o).
//
// start_ok_o (registered) tells the caller when a new input may be accepted
// into its stage-0 register so that it loads here at the next edge with no
// wait: the register is empty, or holds an operation with c >= Iterations - 1
// (done at the next edge, or done and waiting for the post-stage).
`default_nettype none

module cordic_serial #(
  parameter integer Function   = 0,   // 0 translate, 1 rotate
  parameter integer Iterations = 16,  // >= 2
  parameter integer XyWidth    = 31,
  parameter integer ZWidth     = 30,
  parameter integer SideWidth  = 17,
  // atan(2^-i) * 2^(14 + GuardBits), rounded, entry i at bits [64 i +: 64]
  parameter [24*64-1:0] AtanTable = {24{64'd0}}
) (
  input  wire                      clk_i,
  input  wire                      rst_ni,       // synchronous, active low
  input  wire                      in_valid_i,
  output wire                      in_ready_o,
  output wire                      start_ok_o,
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
  localparam integer N  = Iterations;
  localparam integer CW  = $clog2(N + 1);  // count 0..N
  localparam integer SHW = $clog2(N);      // shift 0..N-1
  localparam integer RomDepth = 1 << SHW;
  localparam [31:0]   NLast32   = N - 1;
  localparam [31:0]   N32       = N;
  localparam [CW-1:0] CountLast = NLast32[CW-1:0];
  localparam [CW-1:0] CountDone = N32[CW-1:0];

  generate
    if (N < 2) begin : g_bad_iterations
      initial begin
        $display("%%Error: cordic_serial: Iterations must be >= 2");
        $finish;
      end
    end
  endgenerate

  // atan ROM, indexed by the micro-rotation number; 64-bit entries, so the
  // index is a shift (entries >= N are unused, 0).
  wire [RomDepth*64-1:0] rom;
  genvar j;
  generate
    for (j = 0; j < RomDepth; j = j + 1) begin : g_rom
      if (j < N) begin : g_entry
        assign rom[j*64 +: 64] = AtanTable[j*64 +: 64];
      end else begin : g_pad
        assign rom[j*64 +: 64] = 64'd0;
      end
    end
  endgenerate

  reg                      busy_q;   // the iteration register holds an operation
  reg [CW-1:0]             count_q;  // micro-rotations done on it
  reg signed [XyWidth-1:0] x_q;
  reg signed [XyWidth-1:0] y_q;
  reg signed [ZWidth-1:0]  z_q;
  reg [SideWidth-1:0]      side_q;

  wire done  = busy_q & (count_q == CountDone);
  wire free  = ~busy_q | (done & out_ready_i);
  wire load  = in_valid_i & free;
  wire step  = busy_q & ~done;

  // One datapath: micro-rotation 0 on the input while loading, else
  // micro-rotation count_q on the register.
  wire [SHW-1:0]            sh  = load ? {SHW{1'b0}} : count_q[SHW-1:0];  // count_q < N while stepping
  wire signed [XyWidth-1:0] x_s = load ? x_i : x_q;
  wire signed [XyWidth-1:0] y_s = load ? y_i : y_q;
  wire signed [ZWidth-1:0]  z_s = load ? z_i : z_q;
  wire [63:0]               a64 = rom[{sh, 6'd0} +: 64];
  wire signed [ZWidth-1:0]  a   = a64[ZWidth-1:0];
  wire [63-ZWidth:0]        unused_a64 = a64[63:ZWidth];  // 0 for every entry
  wire signed [XyWidth-1:0] x_d;
  wire signed [XyWidth-1:0] y_d;
  wire signed [ZWidth-1:0]  z_d;

  cordic_micro #(
    .Function(Function),
    .XyWidth (XyWidth),
    .ZWidth  (ZWidth)
  ) u_micro (
    .x_i (x_s),
    .y_i (y_s),
    .z_i (z_s),
    .dx_i(y_s >>> sh),
    .dy_i(x_s >>> sh),
    .a_i (a),
    .x_o (x_d),
    .y_o (y_d),
    .z_o (z_d)
  );

  always @(posedge clk_i) begin
    if (!rst_ni) begin
      busy_q  <= 1'b0;
      count_q <= {CW{1'b0}};
      x_q     <= {XyWidth{1'b0}};
      y_q     <= {XyWidth{1'b0}};
      z_q     <= {ZWidth{1'b0}};
      side_q  <= {SideWidth{1'b0}};
    end else if (load) begin
      busy_q  <= 1'b1;
      count_q <= {{(CW-1){1'b0}}, 1'b1};
      x_q     <= x_d;
      y_q     <= y_d;
      z_q     <= z_d;
      side_q  <= side_i;
    end else if (step) begin
      count_q <= count_q + 1'b1;
      x_q     <= x_d;
      y_q     <= y_d;
      z_q     <= z_d;
    end else if (free) begin
      busy_q  <= 1'b0;  // the done result left
    end
  end

  assign in_ready_o  = free;
  assign start_ok_o  = ~busy_q | (count_q >= CountLast);
  assign out_valid_o = done;
  assign x_o         = x_q;
  assign y_o         = y_q;
  assign z_o         = z_q;
  assign side_o      = side_q;
endmodule

`default_nettype wire
