// AXI4-Stream flow control shared by update_unit and collision_unit: input
// acceptance, the schedule counter (iterative) or the stage valids
// (pipelined), TUSER/TLAST carried with their beat, and the output register
// with back-pressure. The unit keeps only its datapath, driven by cnt / load,
// and hands back the result; docs/rtl_axis_unit_pipe.md has the contract.
//
//   Pipelined = 0 (iterative): one beat in flight. cnt is the cycle of the
//     schedule (0 idle, 1..Latency) and stops at Latency until the output
//     register may load; s_tready = idle || (last cycle && out_en), so
//     II = Latency. load[0] is the acceptance, load[Latency-1:1] are 0.
//   Pipelined = 1: Latency registers (stage 0 is the input register) in
//     front of the output register. A stage loads when it is empty or the
//     one after it may load (bubbles collapse); s_tready = enable of stage 0.
//     load[s] says a beat enters stage s; cnt is 0.
//
// Either way a beat accepted at edge k is in the output register from edge
// k + Latency on unless the output is stalled, and result is sampled at
// that edge (so it must be the datapath's value of the beat in its last
// cycle / stage). A stalled output holds TVALID, TDATA, TUSER and TLAST.
// s_tready depends combinationally on m_tready, never on a TVALID, unless
// OutSlice = 1: a skid register behind the output register then takes the
// beat m_tready refuses, so the internal ready is a register (!skid full)
// and the m_tready -> s_tready path is cut. An unstalled beat passes the
// empty skid combinationally (same latency); under back-pressure one more
// beat is buffered, so the stall timing differs from OutSlice = 0 (the
// TLM's), hence off by default.
// Reset: synchronous, active low, clears every register but the skid's
// data (read only while the skid is full). The output data register keeps
// its reset: m_tdata is visible, and compared, before the first beat.
`default_nettype none

module axis_unit_pipe #(
  parameter integer Pipelined = 0,   // 0: iterative, 1: pipelined
  parameter integer Latency   = 8,   // L; iterative: 1..15 (cnt is 4 bits)
  parameter integer DataWidth = 72,  // result / m_tdata
  parameter integer UserWidth = 16,  // s_tuser / m_tuser
  parameter integer OutSlice  = 0    // 1: register slice on the m_tready path
) (
  input  wire                 aclk,
  input  wire                 aresetn,

  input  wire                 s_tvalid,
  output wire                 s_tready,
  input  wire [UserWidth-1:0] s_tuser,
  input  wire                 s_tlast,

  output wire [Latency-1:0]   load,    // a beat enters stage s this cycle
  output wire [3:0]           cnt,     // iterative: cycle of the schedule
  input  wire [DataWidth-1:0] result,  // datapath output, for m_tdata

  output wire                 m_tvalid,
  input  wire                 m_tready,
  output wire [DataWidth-1:0] m_tdata,
  output wire [UserWidth-1:0] m_tuser,
  output wire                 m_tlast
);

  localparam integer SideWidth = UserWidth + 1;  // {TLAST, TUSER}

  // The output register.
  reg                 out_valid_q;
  reg [DataWidth-1:0] out_data_q;
  reg [SideWidth-1:0] out_side_q;
  wire                m_ready_i;   // the output register is being emptied
  wire                out_en = !out_valid_q || m_ready_i;  // may load
  wire                out_load;    // a result enters the output register
  wire [SideWidth-1:0] out_side_d;

  always @(posedge aclk) begin
    if (!aresetn) begin
      out_valid_q <= 1'b0;
      out_data_q  <= {DataWidth{1'b0}};
      out_side_q  <= {SideWidth{1'b0}};
    end else if (out_en) begin
      out_valid_q <= out_load;
      if (out_load) begin
        out_data_q <= result;
        out_side_q <= out_side_d;
      end
    end
  end

  if (OutSlice != 0) begin : g_slice
    reg                 skid_valid_q;
    reg [DataWidth-1:0] skid_data_q;
    reg [SideWidth-1:0] skid_side_q;

    always @(posedge aclk) begin
      if (!aresetn) begin
        skid_valid_q <= 1'b0;
      end else if (skid_valid_q) begin
        if (m_tready) skid_valid_q <= 1'b0;
      end else begin
        skid_valid_q <= out_valid_q && !m_tready;  // taken internally, refused outside
      end
    end
    // Loaded whenever empty; read only while full.
    always @(posedge aclk) begin
      if (!skid_valid_q) begin
        skid_data_q <= out_data_q;
        skid_side_q <= out_side_q;
      end
    end

    assign m_ready_i = !skid_valid_q;
    assign m_tvalid  = out_valid_q || skid_valid_q;
    assign m_tdata   = skid_valid_q ? skid_data_q : out_data_q;
    assign m_tuser   = skid_valid_q ? skid_side_q[UserWidth-1:0] : out_side_q[UserWidth-1:0];
    assign m_tlast   = skid_valid_q ? skid_side_q[UserWidth] : out_side_q[UserWidth];
  end else begin : g_no_slice
    assign m_ready_i = m_tready;
    assign m_tvalid  = out_valid_q;
    assign m_tdata   = out_data_q;
    assign m_tuser   = out_side_q[UserWidth-1:0];
    assign m_tlast   = out_side_q[UserWidth];
  end

`ifndef SYNTHESIS
  axis_checker #(.DataWidth(DataWidth), .UserWidth(UserWidth)) u_m_check (
    .aclk(aclk), .aresetn(aresetn), .tvalid(m_tvalid), .tready(m_tready),
    .tdata(m_tdata), .tuser(m_tuser), .tlast(m_tlast)
  );
`endif

  if (Pipelined == 0) begin : g_iterative
    localparam [3:0] LastCycle = Latency[3:0];

    reg [3:0]           cnt_q;   // 0: idle, 1..Latency: cycle of the schedule
    reg [SideWidth-1:0] side_q;  // the beat's TLAST, TUSER

    wire done = (cnt_q == LastCycle) && out_en;
    assign s_tready = (cnt_q == 4'd0) || done;
    wire accept = s_tvalid && s_tready;

    always @(posedge aclk) begin
      if (!aresetn) begin
        cnt_q  <= 4'd0;
        side_q <= {SideWidth{1'b0}};
      end else begin
        if (accept) begin
          cnt_q  <= 4'd1;
          side_q <= {s_tlast, s_tuser};
        end else if (done) begin
          cnt_q <= 4'd0;
        end else if (cnt_q != 4'd0 && cnt_q != LastCycle) begin
          cnt_q <= cnt_q + 4'd1;
        end
      end
    end

    // Only the acceptance is a load; a vector so both variants share ports.
    reg [Latency-1:0] load_r;
    always @(*) begin
      load_r    = {Latency{1'b0}};
      load_r[0] = accept;
    end

    assign load       = load_r;
    assign cnt        = cnt_q;
    assign out_load   = done;
    assign out_side_d = side_q;

  end else begin : g_pipelined
    reg [Latency-1:0]           valid_q;
    reg [Latency*SideWidth-1:0] side_q;  // stage s at [s*SideWidth +: SideWidth]

    // What is offered to stage s (s = Latency: the output register).
    wire [Latency:0]                 in_valid = {valid_q, s_tvalid};
    wire [(Latency+1)*SideWidth-1:0] in_side  = {side_q, s_tlast, s_tuser};

    // en[s]: stage s may load (it is empty or is being emptied). One block,
    // so the chain is not a (per-bus) combinational loop for Verilator.
    reg [Latency-1:0] en;
    integer s;
    always @(*) begin
      en[Latency-1] = !valid_q[Latency-1] || out_en;
      for (s = Latency - 2; s >= 0; s = s - 1) begin
        en[s] = !valid_q[s] || en[s + 1];
      end
    end

    assign load = en & in_valid[Latency-1:0];

    integer k;
    always @(posedge aclk) begin
      if (!aresetn) begin
        valid_q <= {Latency{1'b0}};
        side_q  <= {(Latency*SideWidth){1'b0}};
      end else begin
        for (k = 0; k < Latency; k = k + 1) begin
          if (en[k]) valid_q[k] <= in_valid[k];
          if (load[k]) side_q[k*SideWidth +: SideWidth] <= in_side[k*SideWidth +: SideWidth];
        end
      end
    end

    assign s_tready   = en[0];
    assign cnt        = 4'd0;
    assign out_load   = in_valid[Latency];
    assign out_side_d = in_side[Latency*SideWidth +: SideWidth];
  end

endmodule

`default_nettype wire
