// Unit dispatcher: one controller's request channel fanned out to Units
// identical units (a robot's private collision units, docs/rtl_accelerator.md),
// their results merged back in request order. The RTL twin of
// tlm/protocol/round_robin_arbiter.* with one client:
//
//   - a request is granted, at the first edge its TVALID is high, to the unit
//     with the fewest transactions in flight (lowest index on ties); a unit's
//     request channel is busy from the grant to the unit's acceptance (the
//     TLM's BEGIN_REQ .. END_REQ), and with one client no other request
//     exists meanwhile, so every unit is free at a grant;
//   - a unit's in-flight count rises at its grant and drops for grants at
//     edges after the edge its result was shown (its result TVALID rose), as
//     the TLM's registered release: the grant logic sees count - shown;
//   - results go to the controller in acceptance order (a queue of unit
//     indices; with identical units that is also their arrival order, the
//     TLM's), one per cycle: only the head unit's result TREADY follows the
//     controller's.
//
// The grant is combinational from registers (the counts, the commitment, the
// queue head) and the units' result TVALID; it never depends on a TREADY of
// the request side, so no combinational loop through the units.
// Reset: synchronous, active low.
`default_nettype none
`include "mrca_axis_widths.vh"

module unit_dispatch #(
  parameter integer Units  = 1,    // units behind the dispatcher, >= 1
  parameter integer InW    = `MRCA_COLLISION_UNIT_REQUEST_W,  // request TDATA width
  parameter integer OutW   = `MRCA_COLLISION_UNIT_RESPONSE_W,  // result TDATA width
  parameter integer Depth  = 8     // results outstanding at most (queue), >= 1
) (
  input  wire                 aclk,
  input  wire                 aresetn,

  // From the controller.
  input  wire                 s_axis_req_tvalid,
  output wire                 s_axis_req_tready,
  input  wire [InW-1:0]       s_axis_req_tdata,
  input  wire [15:0]          s_axis_req_tuser,
  input  wire                 s_axis_req_tlast,

  // To the units (unit k's slice).
  output wire [Units-1:0]       m_axis_req_tvalid,
  input  wire [Units-1:0]       m_axis_req_tready,
  output wire [Units*InW-1:0]   m_axis_req_tdata,
  output wire [Units*16-1:0]    m_axis_req_tuser,
  output wire [Units-1:0]       m_axis_req_tlast,

  // From the units.
  input  wire [Units-1:0]       s_axis_res_tvalid,
  output wire [Units-1:0]       s_axis_res_tready,
  input  wire [Units*OutW-1:0]  s_axis_res_tdata,
  input  wire [Units*16-1:0]    s_axis_res_tuser,
  input  wire [Units-1:0]       s_axis_res_tlast,

  // To the controller.
  output wire                 m_axis_res_tvalid,
  input  wire                 m_axis_res_tready,
  output wire [OutW-1:0]      m_axis_res_tdata,
  output wire [15:0]          m_axis_res_tuser,
  output wire                 m_axis_res_tlast
);
  generate
    if (Units < 1 || Units > 255) begin : g_bad_units
      initial begin
        $display("%%Error: unit_dispatch: Units must lie in 1..255");
        $finish;
      end
    end
    if (Depth < 1 || Depth > 255) begin : g_bad_depth
      initial begin
        $display("%%Error: unit_dispatch: Depth must lie in 1..255");
        $finish;
      end
    end
  endgenerate

  localparam integer CW = 9;  // counts and indices (0..255 and a spare bit)

  // The result queue's occupancy (below): a full queue holds requests back.
  localparam [31:0]   Depth32 = Depth;
  localparam [CW-1:0] DepthC  = Depth32[CW-1:0];
  reg  [CW-1:0] q_n_q;        // queue entries
  wire          q_full  = (q_n_q == DepthC);

  // --- grant -----------------------------------------------------------------
  reg           commit_q;     // a granted request waits for its unit
  reg  [CW-1:0] commit_unit_q;
  reg  [Units-1:0] shown_q;   // unit k's current result was already released
  wire [Units*CW-1:0] load;   // in-flight count seen by a grant at this edge
  wire [Units-1:0]    release_now;  // unit k's result shows in this cycle

  // Lowest-index unit of least load.
  reg [CW-1:0] best_idx;
  reg [CW-1:0] best_load;
  integer b;
  always @* begin
    best_idx  = {CW{1'b0}};
    best_load = load[0 +: CW];
    for (b = 1; b < Units; b = b + 1) begin
      if (load[b*CW +: CW] < best_load) begin
        best_idx  = b[CW-1:0];
        best_load = load[b*CW +: CW];
      end
    end
  end

  genvar k;
  generate
    for (k = 0; k < Units; k = k + 1) begin : g_unit
      localparam [CW-1:0] Idx = k;
      reg [CW-1:0] count_q;
      wire sel = commit_q ? (commit_unit_q == Idx) : (best_idx == Idx);
      wire grant_k = s_axis_req_tvalid & ~commit_q & sel;  // the grant edge
      assign release_now[k] = s_axis_res_tvalid[k] & ~shown_q[k];
      assign load[k*CW +: CW] = count_q - {{(CW-1){1'b0}}, release_now[k]};
      always @(posedge aclk) begin
        if (!aresetn) begin
          count_q    <= {CW{1'b0}};
          shown_q[k] <= 1'b0;
        end else begin
          count_q    <= load[k*CW +: CW] + {{(CW-1){1'b0}}, grant_k};
          // Shown stays set while the result waits; a taken result clears it
          // (a following result in the same register is a new one).
          shown_q[k] <= s_axis_res_tvalid[k] & ~(s_axis_res_tvalid[k] & s_axis_res_tready[k]);
        end
      end

      assign m_axis_req_tvalid[k]           = s_axis_req_tvalid & sel & ~q_full;
      assign m_axis_req_tdata[k*InW +: InW] = s_axis_req_tdata;
      assign m_axis_req_tuser[k*16 +: 16]   = s_axis_req_tuser;
      assign m_axis_req_tlast[k]            = s_axis_req_tlast;
    end
  endgenerate

  wire [CW-1:0] target = commit_q ? commit_unit_q : best_idx;
  wire          req_hs = s_axis_req_tvalid & s_axis_req_tready;
  assign s_axis_req_tready = |(m_axis_req_tready & m_axis_req_tvalid);

  always @(posedge aclk) begin
    if (!aresetn) begin
      commit_q      <= 1'b0;
      commit_unit_q <= {CW{1'b0}};
    end else if (req_hs) begin
      commit_q      <= 1'b0;
    end else if (s_axis_req_tvalid & ~commit_q) begin
      commit_q      <= 1'b1;  // granted, the unit has not taken it yet
      commit_unit_q <= target;
    end
  end

  // --- result order: a queue of the accepting units' indices -----------------
  reg  [Depth*CW-1:0] q_q;     // entry 0 is the head
  wire          q_empty = (q_n_q == {CW{1'b0}});
  wire [CW-1:0] head    = q_q[0 +: CW];
  wire          res_hs  = m_axis_res_tvalid & m_axis_res_tready;

  wire [CW-1:0] wpos = q_n_q - {{(CW-1){1'b0}}, res_hs};  // where a new index goes
  integer i;
  always @(posedge aclk) begin
    if (!aresetn) begin
      q_q   <= {(Depth*CW){1'b0}};
      q_n_q <= {CW{1'b0}};
    end else begin
      if (res_hs) begin
        for (i = 0; i < Depth - 1; i = i + 1) q_q[i*CW +: CW] <= q_q[(i+1)*CW +: CW];
        q_q[(Depth-1)*CW +: CW] <= {CW{1'b0}};
      end
      if (req_hs) begin
        for (i = 0; i < Depth; i = i + 1) begin
          if (wpos == i[CW-1:0]) q_q[i*CW +: CW] <= target;
        end
      end
      q_n_q <= q_n_q + {{(CW-1){1'b0}}, req_hs} - {{(CW-1){1'b0}}, res_hs};
    end
  end

  generate
    for (k = 0; k < Units; k = k + 1) begin : g_res
      localparam [CW-1:0] Idx = k;
      assign s_axis_res_tready[k] = ~q_empty & (head == Idx) & m_axis_res_tready;
    end
  endgenerate

  // The head unit's result (Units-way mux).
  reg          r_valid;
  reg [OutW-1:0] r_data;
  reg [15:0]   r_user;
  reg          r_last;
  integer u;
  always @* begin
    r_valid = 1'b0;
    r_data  = {OutW{1'b0}};
    r_user  = 16'd0;
    r_last  = 1'b0;
    for (u = 0; u < Units; u = u + 1) begin
      if (head == u[CW-1:0]) begin
        r_valid = s_axis_res_tvalid[u];
        r_data  = s_axis_res_tdata[u*OutW +: OutW];
        r_user  = s_axis_res_tuser[u*16 +: 16];
        r_last  = s_axis_res_tlast[u];
      end
    end
  end
  assign m_axis_res_tvalid = ~q_empty & r_valid;
  assign m_axis_res_tdata  = r_data;
  assign m_axis_res_tuser  = r_user;
  assign m_axis_res_tlast  = r_last;
`ifndef SYNTHESIS
  // Every output channel keeps the AXI4-Stream rules.
  genvar u_chk;
  for (u_chk = 0; u_chk < Units; u_chk = u_chk + 1) begin : g_req_check
    axis_checker #(.DataWidth(InW), .UserWidth(16)) u_check (
      .aclk(aclk), .aresetn(aresetn), .tvalid(m_axis_req_tvalid[u_chk]), .tready(m_axis_req_tready[u_chk]),
      .tdata(m_axis_req_tdata[u_chk*InW +: InW]), .tuser(m_axis_req_tuser[u_chk*16 +: 16]),
      .tlast(m_axis_req_tlast[u_chk]));
  end
  axis_checker #(.DataWidth(OutW), .UserWidth(16)) u_res_check (
    .aclk(aclk), .aresetn(aresetn), .tvalid(m_axis_res_tvalid), .tready(m_axis_res_tready),
    .tdata(m_axis_res_tdata), .tuser(m_axis_res_tuser), .tlast(m_axis_res_tlast));
`endif

endmodule

`default_nettype wire
