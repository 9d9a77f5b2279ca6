// CORDIC, translate or rotate, as one Xilinx CORDIC v6.0 (PG105) core
// configured for one function (the thesis uses two IPs): AXI4-Stream
// s_axis_cartesian (+ s_axis_phase for rotate) -> m_axis_dout. Bit-exact with
// tlm/golden/cordic.{hpp,cpp} for every supported parameter value; the
// micro-architectures, widths and timing are described in docs/rtl_cordic.md.
//
// TDATA (tlm/protocol/axis_fields.cpp, fields little-end first):
//   s_axis_cartesian_tdata [31:0]: [15:0] x, [31:16] y       (Fix16_14)
//   s_axis_phase_tdata     [15:0]: [15:0] phase              (Fix16_13 rad)
//   m_axis_dout_tdata      [39:0]: translate [15:0] magnitude (Fix16_14),
//                                  [31:16] phase (Fix16_13), [32] overflow;
//                                  rotate    [15:0] x, [31:16] y (Fix16_14),
//                                  [32] overflow; [39:33] reserved, 0.
//   TUSER (16-bit robot id) and TLAST travel with the operation from
//   s_axis_cartesian to m_axis_dout.
//
// Timing: an input transferred at edge k makes m_axis_dout_tvalid high from
// edge k + S + 2 on unless the output stalls, S = Iterations (Serial = 1)
// or ceil(Iterations / RotationsPerStage) (Serial = 0); the next input can
// be transferred at edge k + 1 (Serial = 0) or k + Iterations (Serial = 1)
// at the earliest.
//
// Rotate join rule: an operation starts when both s_axis_cartesian and
// s_axis_phase hold a beat; both beats transfer at the same edge (each
// TREADY waits for the other channel's TVALID), the earlier beat waits with
// its TVALID held. Translate has no phase channel: s_axis_phase_tready is 0
// and its inputs are ignored.
`default_nettype none
`include "mrca_axis_widths.vh"

module cordic #(
  parameter integer Function         = 0,   // 0 translate, 1 rotate
  parameter integer Iterations       = 16,  // micro-rotations, 8..24
  parameter integer GuardBits        = 13,  // extra fractional bits, 0..24
  parameter integer Serial           = 0,   // 0 parallel (II 1), 1 word-serial (II Iterations)
  parameter integer RotationsPerStage = 1,  // parallel: micro-rotations per register stage, 1..Iterations
  parameter integer CoarseRotation   = 1,   // full-circle pre-rotation
  parameter integer GainCompensation = 1    // multiply by 1/K
) (
  input  wire        aclk,
  input  wire        aresetn,  // synchronous, active low

  input  wire        s_axis_cartesian_tvalid,
  output wire        s_axis_cartesian_tready,
  input  wire [`MRCA_CORDIC_TRANSLATE_CARTESIAN_W-1:0] s_axis_cartesian_tdata,
  input  wire [15:0] s_axis_cartesian_tuser,
  input  wire        s_axis_cartesian_tlast,

  input  wire        s_axis_phase_tvalid,
  output wire        s_axis_phase_tready,
  input  wire [`MRCA_CORDIC_ROTATE_PHASE_W-1:0]       s_axis_phase_tdata,

  output wire        m_axis_dout_tvalid,
  input  wire        m_axis_dout_tready,
  output wire [`MRCA_CORDIC_TRANSLATE_DOUT_W-1:0]      m_axis_dout_tdata,
  output wire [15:0] m_axis_dout_tuser,
  output wire        m_axis_dout_tlast
);

`include "mrca_axis_fields.vh"

  // --- parameter checks: an %Error line, then $finish (Yosys stops at ------
  // elaboration, simulators at time 0; Verilog-2005 has no $error task)
  generate
    // One port list serves both functions: their channels must agree.
    if (CordicTranslateCartesianW != CordicRotateCartesianW || CordicTranslateDoutW != CordicRotateDoutW)
    begin : g_bad_channels
      initial begin
        $display("%%Error: cordic: translate and rotate channel widths differ (tlm/protocol/axis_fields.cpp)");
        $finish;
      end
    end
    if (Function != 0 && Function != 1) begin : g_bad_function
      initial begin
        $display("%%Error: cordic: Function must be 0 (translate) or 1 (rotate)");
        $finish;
      end
    end
    if (Iterations < 8 || Iterations > 24) begin : g_bad_iterations
      initial begin
        $display("%%Error: cordic: Iterations must lie in 8..24");
        $finish;
      end
    end
    if (GuardBits < 0 || GuardBits > 24) begin : g_bad_guard_bits
      initial begin
        $display("%%Error: cordic: GuardBits must lie in 0..24");
        $finish;
      end
    end
    if (Serial != 0 && Serial != 1) begin : g_bad_serial
      initial begin
        $display("%%Error: cordic: Serial must be 0 (parallel) or 1 (word-serial)");
        $finish;
      end
    end
    if (RotationsPerStage < 1 || RotationsPerStage > Iterations ||
        (Serial != 0 && RotationsPerStage != 1)) begin : g_bad_per_stage
      initial begin
        $display("%%Error: cordic: RotationsPerStage must lie in 1..Iterations (1 when Serial)");
        $finish;
      end
    end
    if (CoarseRotation != 0 && CoarseRotation != 1) begin : g_bad_coarse
      initial begin
        $display("%%Error: cordic: CoarseRotation must be 0 or 1");
        $finish;
      end
    end
    if (GainCompensation != 0 && GainCompensation != 1) begin : g_bad_gain
      initial begin
        $display("%%Error: cordic: GainCompensation must be 0 or 1");
        $finish;
      end
    end
  endgenerate

  // --- constants (tlm/golden/cordic.cpp, generated with 60-digit arithmetic) -
  // atan(2^-i) * 2^60, rounded to nearest.
  function automatic [63:0] atan60(input integer i);
    case (i)
      0:  atan60 = 64'd905502432259640355;
      1:  atan60 = 64'd534549298976576474;
      2:  atan60 = 64'd282441168888798124;
      3:  atan60 = 64'd143371547418228444;
      4:  atan60 = 64'd71963988336308046;
      5:  atan60 = 64'd36017075762092179;
      6:  atan60 = 64'd18012932708689205;
      7:  atan60 = 64'd9007016009513623;
      8:  atan60 = 64'd4503576721087964;
      9:  atan60 = 64'd2251796950380271;
      10: atan60 = 64'd1125899548928887;
      11: atan60 = 64'd562949908682076;
      12: atan60 = 64'd281474971118251;
      13: atan60 = 64'd140737487656277;
      14: atan60 = 64'd70368744090283;
      15: atan60 = 64'd35184372077909;
      16: atan60 = 64'd17592186043051;
      17: atan60 = 64'd8796093022037;
      18: atan60 = 64'd4398046511083;
      19: atan60 = 64'd2199023255549;
      20: atan60 = 64'd1099511627776;
      21: atan60 = 64'd549755813888;
      22: atan60 = 64'd274877906944;
      23: atan60 = 64'd137438953472;
      default: atan60 = 64'd0;
    endcase
  endfunction

  // round(2^32 / K(n)), K(n) = prod_{i<n} sqrt(1 + 2^-2i): unsigned Q0.32.
  function automatic [31:0] inv_gain32(input integer n);
    case (n)
      8:  inv_gain32 = 32'd2608158028;
      9:  inv_gain32 = 32'd2608138129;
      10: inv_gain32 = 32'd2608133154;
      11: inv_gain32 = 32'd2608131911;
      12: inv_gain32 = 32'd2608131600;
      13: inv_gain32 = 32'd2608131522;
      14: inv_gain32 = 32'd2608131503;
      15: inv_gain32 = 32'd2608131498;
      16: inv_gain32 = 32'd2608131497;
      default: inv_gain32 = 32'd2608131496;  // n = 17..24
    endcase
  endfunction

  // A non-negative 2^-60 constant rounded to nearest at 2^-f (f < 60).
  function automatic [63:0] at_frac(input [63:0] c60, input integer f);
    at_frac = (c60 + (64'd1 << (59 - f))) >> (60 - f);
  endfunction

  // The atan table at 2^-f, entry i at bits [64 i +: 64].
  function automatic [24*64-1:0] atan_table(input integer f);
    integer i;
    begin
      atan_table = {24*64{1'b0}};
      for (i = 23; i >= 0; i = i - 1) begin
        atan_table = (atan_table << 64) | {{23*64{1'b0}}, at_frac(atan60(i), f)};
      end
    end
  endfunction

  localparam [63:0] QuarterPi60      = 64'd905502432259640355;
  localparam [63:0] HalfPi60         = 64'd1811004864519280711;
  localparam [63:0] ThreeQuarterPi60 = 64'd2716507296778921066;
  localparam [63:0] Pi60             = 64'd3622009729038561421;
  localparam [63:0] TwoPi60          = 64'd7244019458077122842;

  // --- widths (docs/rtl_cordic.md) ------------------------------------------
  localparam integer G  = GuardBits;
  localparam integer F  = 14 + G;   // fractional bits of X, Y (Fix16_14 units) and Z (rad)
  localparam integer XW = 18 + G;   // X, Y: |X| <= K(n) sqrt(2) 2^15 < 2^17 Fix16_14 LSB (int16 corners)
  localparam integer ZW = 17 + G;   // Z: |Z| < 4 rad
  localparam integer PW = (GainCompensation != 0) ? XW + 32 : XW;  // gain product
  localparam integer PS = (GainCompensation != 0) ? G + 32 : G;    // its rounding shift
  localparam integer SW = (Function == 0) ? 19 : 17;  // side band: [zero, flip,] tlast, tuser

  localparam [24*64-1:0] AtanTab = atan_table(F);
  localparam [31:0]      InvK    = inv_gain32(Iterations);

  // --- input join and stage 0 (pre-stage: scaling, coarse rotation) --------
  wire start_ok;       // core: a new operation may start now (serial schedule)
  wire core_in_ready;  // core takes stage 0 at this edge
  reg  pre_valid_q;
  wire pre_free = ~pre_valid_q | core_in_ready;
  // Parallel: stage 0 loads whenever it is free (elastic chain). Serial: only
  // into an empty stage 0, and only when the iteration register will take
  // the operation at the next edge (II = Iterations, no queueing).
  wire ready_int = ((Serial != 0) ? ~pre_valid_q : pre_free) & start_ok;
  wire accept;

  wire signed [XW-1:0] pre_x_d;
  wire signed [XW-1:0] pre_y_d;
  wire signed [ZW-1:0] pre_z_d;
  wire [SW-1:0]        pre_side_d;

  generate
    if (Function == 0) begin : g_in_translate
      assign s_axis_cartesian_tready = ready_int;
      assign s_axis_phase_tready     = 1'b0;
      assign accept                  = s_axis_cartesian_tvalid & ready_int;
      wire unused_phase = ^{s_axis_phase_tvalid, s_axis_phase_tdata};

      wire flip;
      wire zero;
      cordic_pre_translate #(
        .CoarseRotation(CoarseRotation),
        .GuardBits     (G),
        .XyWidth       (XW),
        .ZWidth        (ZW),
        .Pi            (at_frac(Pi60, F))
      ) u_pre (
        .x_i   (s_axis_cartesian_tdata[CordicTranslateCartesianXLsb +: 16]),
        .y_i   (s_axis_cartesian_tdata[CordicTranslateCartesianYLsb +: 16]),
        .x_o   (pre_x_d),
        .y_o   (pre_y_d),
        .z_o   (pre_z_d),
        .flip_o(flip),
        .zero_o(zero)
      );
      assign pre_side_d = {zero, flip, s_axis_cartesian_tlast, s_axis_cartesian_tuser};
    end else begin : g_in_rotate
      assign s_axis_cartesian_tready = ready_int & s_axis_phase_tvalid;
      assign s_axis_phase_tready     = ready_int & s_axis_cartesian_tvalid;
      assign accept = ready_int & s_axis_cartesian_tvalid & s_axis_phase_tvalid;

      cordic_pre_rotate #(
        .CoarseRotation(CoarseRotation),
        .GuardBits     (G),
        .XyWidth       (XW),
        .ZWidth        (ZW),
        .QuarterPi     (at_frac(QuarterPi60, F)),
        .HalfPi        (at_frac(HalfPi60, F)),
        .ThreeQuarterPi(at_frac(ThreeQuarterPi60, F)),
        .Pi            (at_frac(Pi60, F)),
        .TwoPi         (at_frac(TwoPi60, F))
      ) u_pre (
        .x_i    (s_axis_cartesian_tdata[CordicRotateCartesianXLsb +: 16]),
        .y_i    (s_axis_cartesian_tdata[CordicRotateCartesianYLsb +: 16]),
        .phase_i(s_axis_phase_tdata[CordicRotatePhasePhaseLsb +: 16]),
        .x_o    (pre_x_d),
        .y_o    (pre_y_d),
        .z_o    (pre_z_d)
      );
      assign pre_side_d = {s_axis_cartesian_tlast, s_axis_cartesian_tuser};
    end
  endgenerate

  reg signed [XW-1:0] pre_x_q;
  reg signed [XW-1:0] pre_y_q;
  reg signed [ZW-1:0] pre_z_q;
  reg [SW-1:0]        pre_side_q;

  always @(posedge aclk) begin
    if (!aresetn) begin
      pre_valid_q <= 1'b0;
      pre_x_q     <= {XW{1'b0}};
      pre_y_q     <= {XW{1'b0}};
      pre_z_q     <= {ZW{1'b0}};
      pre_side_q  <= {SW{1'b0}};
    end else begin
      if (pre_free) pre_valid_q <= accept;
      if (accept) begin
        pre_x_q    <= pre_x_d;
        pre_y_q    <= pre_y_d;
        pre_z_q    <= pre_z_d;
        pre_side_q <= pre_side_d;
      end
    end
  end

  // --- micro-rotations ------------------------------------------------------
  wire                 core_out_valid;
  wire                 core_out_ready;
  wire signed [XW-1:0] core_x;
  wire signed [XW-1:0] core_y;
  wire signed [ZW-1:0] core_z;
  wire [SW-1:0]        core_side;

  generate
    if (Serial != 0) begin : g_serial
      cordic_serial #(
        .Function  (Function),
        .Iterations(Iterations),
        .XyWidth   (XW),
        .ZWidth    (ZW),
        .SideWidth (SW),
        .AtanTable (AtanTab)
      ) u_core (
        .clk_i      (aclk),
        .rst_ni     (aresetn),
        .in_valid_i (pre_valid_q),
        .in_ready_o (core_in_ready),
        .start_ok_o (start_ok),
        .x_i        (pre_x_q),
        .y_i        (pre_y_q),
        .z_i        (pre_z_q),
        .side_i     (pre_side_q),
        .out_valid_o(core_out_valid),
        .out_ready_i(core_out_ready),
        .x_o        (core_x),
        .y_o        (core_y),
        .z_o        (core_z),
        .side_o     (core_side)
      );
    end else begin : g_parallel
      assign start_ok = 1'b1;
      cordic_pipe #(
        .Function  (Function),
        .Iterations(Iterations),
        .RotationsPerStage(RotationsPerStage),
        .XyWidth   (XW),
        .ZWidth    (ZW),
        .SideWidth (SW),
        .AtanTable (AtanTab)
      ) u_core (
        .clk_i      (aclk),
        .rst_ni     (aresetn),
        .in_valid_i (pre_valid_q),
        .in_ready_o (core_in_ready),
        .x_i        (pre_x_q),
        .y_i        (pre_y_q),
        .z_i        (pre_z_q),
        .side_i     (pre_side_q),
        .out_valid_o(core_out_valid),
        .out_ready_i(core_out_ready),
        .x_o        (core_x),
        .y_o        (core_y),
        .z_o        (core_z),
        .side_o     (core_side)
      );
    end
  endgenerate

  // --- post-stage 1: gain compensation product (and the translate phase) ---
  // --- post-stage 2: rounding, saturation, the output register -------------
  reg  mul_valid_q;
  reg  out_valid_q;
  wire out_free = ~out_valid_q | m_axis_dout_tready;
  wire mul_free = ~mul_valid_q | out_free;
  wire mul_load = mul_free & core_out_valid;
  wire out_load = out_free & mul_valid_q;
  assign core_out_ready = mul_free;

  // Saturation of an 18-bit rounded result into int16: {overflow, value}.
  function automatic [16:0] sat16(input [17:0] r);
    if (r[17:15] == 3'b000 || r[17:15] == 3'b111) sat16 = {1'b0, r[15:0]};
    else if (r[17])                                sat16 = {1'b1, 16'h8000};
    else                                           sat16 = {1'b1, 16'h7fff};
  endfunction

  // X (and Y, rotate) times 1/K, exact: both operands extended to PW bits,
  // the product fits them (|X| 1/K 2^32 < 2^(PW-1)); the multiply is signed,
  // so synthesis trims the copies of the sign to a 31 x 33 bit product.
  // Without gain compensation the register holds X itself (PW = XW).
  wire signed [PW-1:0] gain_x;
  generate
    if (GainCompensation != 0) begin : g_gain_x
      wire signed [PW-1:0] k  = {{(PW-32){1'b0}}, InvK};
      wire signed [PW-1:0] xe = {{(PW-XW){core_x[XW-1]}}, core_x};
      assign gain_x = xe * k;
    end else begin : g_no_gain_x
      assign gain_x = core_x;
    end
  endgenerate

  reg [16:0] mul_side_q;  // tlast, tuser
  reg [16:0] out_side_q;
  reg [32:0] out_data_q;  // overflow, high field, low field

  generate
    if (Function == 0) begin : g_out_translate
      wire [15:0] phase;
      cordic_phase_post #(
        .GuardBits(G),
        .ZWidth   (ZW)
      ) u_phase (
        .z_i    (core_z),
        .flip_i (core_side[17]),
        .zero_i (core_side[18]),
        .phase_o(phase)
      );
      wire [XW-1:0] unused_core_y = core_y;  // vectoring drives y to 0

      reg signed [PW-1:0] mag_q;
      reg [15:0]          phase_q;
      wire signed [17:0]  mag_r;
      cordic_round #(
        .InWidth(PW),
        .Shift  (PS)
      ) u_round (
        .v_i(mag_q),
        .r_o(mag_r)
      );
      wire [16:0] mag_s = sat16(mag_r);

      // The multiplier stage is datapath (read only while mul_valid_q): no
      // reset. The output register keeps its: m_axis_dout shows it.
      always @(posedge aclk) begin
        if (mul_load) begin
          mag_q      <= gain_x;
          phase_q    <= phase;
          mul_side_q <= core_side[16:0];
        end
      end
      always @(posedge aclk) begin
        if (!aresetn) begin
          out_data_q <= 33'd0;
          out_side_q <= 17'd0;
        end else begin
          if (out_load) begin
            out_data_q <= {mag_s[16], phase_q, mag_s[15:0]};
            out_side_q <= mul_side_q;
          end
        end
      end
    end else begin : g_out_rotate
      wire [ZW-1:0] unused_core_z = core_z;  // rotation drives z to 0

      wire signed [PW-1:0] gain_y;
      if (GainCompensation != 0) begin : g_gain_y
        wire signed [PW-1:0] k  = {{(PW-32){1'b0}}, InvK};
        wire signed [PW-1:0] ye = {{(PW-XW){core_y[XW-1]}}, core_y};
        assign gain_y = ye * k;
      end else begin : g_no_gain_y
        assign gain_y = core_y;
      end

      reg signed [PW-1:0] px_q;
      reg signed [PW-1:0] py_q;
      wire signed [17:0]  x_r;
      wire signed [17:0]  y_r;
      cordic_round #(
        .InWidth(PW),
        .Shift  (PS)
      ) u_round_x (
        .v_i(px_q),
        .r_o(x_r)
      );
      cordic_round #(
        .InWidth(PW),
        .Shift  (PS)
      ) u_round_y (
        .v_i(py_q),
        .r_o(y_r)
      );
      wire [16:0] x_s = sat16(x_r);
      wire [16:0] y_s = sat16(y_r);

      // As for translate: no reset on the multiplier stage.
      always @(posedge aclk) begin
        if (mul_load) begin
          px_q       <= gain_x;
          py_q       <= gain_y;
          mul_side_q <= core_side;
        end
      end
      always @(posedge aclk) begin
        if (!aresetn) begin
          out_data_q <= 33'd0;
          out_side_q <= 17'd0;
        end else begin
          if (out_load) begin
            out_data_q <= {x_s[16] | y_s[16], y_s[15:0], x_s[15:0]};
            out_side_q <= mul_side_q;
          end
        end
      end
    end
  endgenerate

  always @(posedge aclk) begin
    if (!aresetn) begin
      mul_valid_q <= 1'b0;
      out_valid_q <= 1'b0;
    end else begin
      if (mul_free) mul_valid_q <= core_out_valid;
      if (out_free) out_valid_q <= mul_valid_q;
    end
  end

  assign m_axis_dout_tvalid = out_valid_q;
  // out_data_q is {overflow, high field, low field}; the fields' places
  // are the function's.
  localparam integer LoLsb  = (Function == 0) ? CordicTranslateDoutMagnitudeLsb : CordicRotateDoutXLsb;
  localparam integer HiLsb  = (Function == 0) ? CordicTranslateDoutPhaseLsb : CordicRotateDoutYLsb;
  localparam integer OvfLsb = (Function == 0) ? CordicTranslateDoutOverflowLsb : CordicRotateDoutOverflowLsb;
  reg [CordicTranslateDoutW-1:0] dout;
  always @(*) begin
    dout                = {CordicTranslateDoutW{1'b0}};
    dout[LoLsb +: 16]   = out_data_q[15:0];
    dout[HiLsb +: 16]   = out_data_q[31:16];
    dout[OvfLsb]        = out_data_q[32];
  end

  assign m_axis_dout_tvalid = out_valid_q;
  assign m_axis_dout_tdata  = dout;
  assign m_axis_dout_tuser  = out_side_q[15:0];
  assign m_axis_dout_tlast  = out_side_q[16];

`ifndef SYNTHESIS
  axis_checker #(.DataWidth(CordicTranslateDoutW), .UserWidth(16)) u_dout_check (
    .aclk(aclk), .aresetn(aresetn), .tvalid(m_axis_dout_tvalid), .tready(m_axis_dout_tready),
    .tdata(m_axis_dout_tdata), .tuser(m_axis_dout_tuser), .tlast(m_axis_dout_tlast)
  );
`endif
endmodule

`default_nettype wire
