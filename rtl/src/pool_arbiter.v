// Pool arbiter: Units identical units shared by Clients initiators (a shared
// pool of the architecture, docs/timing.md; the clients are the robots'
// controllers), on AXI4-Stream. The RTL twin of
// tlm/protocol/round_robin_arbiter.*, cycle for cycle at the pins
// (regress/equiv/pool_arbiter_equiv_test.cpp checks it against the TLM
// arbiter with TLM units); rtl/src/unit_dispatch.v is the one-client case
// written on its own (same grant and release rules; it returns results in
// acceptance order, which equals arrival order when its controller never
// back-pressures).
//
// Ports (client i at [i*W +: W], unit k at [k*W +: W]; every channel has
// TVALID, TREADY, TDATA, TUSER[15:0], TLAST; TDATA, TUSER and TLAST travel
// untouched, the arbiter never reads them):
//   s_axis_req_*   Clients x InW   requests from the clients
//   m_axis_req_*   Units x InW     requests to the units
//   s_axis_res_*   Units x OutW    results from the units
//   m_axis_res_*   Clients x OutW  results to the clients
// Parameters: Clients (1..255), Units (1..255), InW, OutW (TDATA widths),
// Depth (1..255): transactions in flight per unit at most (granted, result
// not yet delivered); a unit holding Depth takes no grant. The TLM has no
// such limit: give at least the unit's own capacity + 1 (pipeline stages,
// output register, the granted beat) or the number of requests the clients
// can have outstanding, whichever is smaller, and it never binds.
//
// Timing (edge E = a rising edge; "visible at E" = high just before E):
//   Grant. A request is pending from the first edge its TVALID is visible
//   until it is granted. At E the units whose request channel is free are
//   the idle ones and those whose granted request is taken at E (the TLM's
//   END_REQ at E frees the channel for a grant at E). The pending requests
//   go, in round-robin order over the clients starting after the client
//   granted last, to those units in order of least load (in flight, then
//   lowest index). A grant to an idle unit shows on its TVALID at E itself
//   (combinational: no cycle where the TLM adds no delay), so the unit takes
//   it at E if its TREADY is high; a grant to a unit whose previous request
//   is taken at E shows from just after E. Second round: a unit that took a
//   first-round grant at E is free again at E (the TLM target's END_REQ at
//   once), and the requests still pending go to those units the same way;
//   they show from just after E. A granted request stays on its unit until
//   the unit takes it (TVALID held, AXI4-Stream); the client's TREADY is
//   the unit's TREADY for it.
//   Load. A unit's load is its requests granted and not yet released; a
//   result is released for grants at edges after it first shows (the TLM's
//   registered release): load = in flight - result TVALID visible.
//   Results. Each unit returns its results in its own acceptance order, so
//   the head of a per-unit queue of client indices owns its visible result.
//   Results of one client go to it in arrival order (the edge their TVALID
//   first showed; at one edge, a result of a unit that was idle before
//   precedes one that follows a result taken at the previous edge, then the
//   lower unit index: the TLM's delta order), one at a time: the oldest is
//   routed combinationally to the client (no cycle added) and only its
//   unit's result TREADY follows the client's; the others hold their unit's
//   result channel until their turn.
//
// Combinational paths: a committed unit's request TREADY decides whether its
// channel is free at E, so the idle units' request TVALID and TDATA depend on
// the committed units' TREADY (never a unit's own TREADY on its own TVALID,
// and a committed unit's TVALID is a register: no loop). The result side
// depends on the units' result TVALID and the clients' result TREADY only.
// Reset: synchronous, active low, every register.
`default_nettype none
`include "mrca_axis_widths.vh"

module pool_arbiter #(
  parameter integer Clients = 2,    // initiators, 1..255
  parameter integer Units   = 1,    // identical units, 1..255
  parameter integer InW     = `MRCA_COLLISION_UNIT_REQUEST_W,  // request TDATA width
  parameter integer OutW    = `MRCA_COLLISION_UNIT_RESPONSE_W,  // result TDATA width
  parameter integer Depth   = 8     // in flight per unit at most, 1..255
) (
  input  wire                   aclk,
  input  wire                   aresetn,

  // From the clients.
  input  wire [Clients-1:0]       s_axis_req_tvalid,
  output wire [Clients-1:0]       s_axis_req_tready,
  input  wire [Clients*InW-1:0]   s_axis_req_tdata,
  input  wire [Clients*16-1:0]    s_axis_req_tuser,
  input  wire [Clients-1:0]       s_axis_req_tlast,

  // To the units.
  output wire [Units-1:0]         m_axis_req_tvalid,
  input  wire [Units-1:0]         m_axis_req_tready,
  output wire [Units*InW-1:0]     m_axis_req_tdata,
  output wire [Units*16-1:0]      m_axis_req_tuser,
  output wire [Units-1:0]         m_axis_req_tlast,

  // From the units.
  input  wire [Units-1:0]         s_axis_res_tvalid,
  output wire [Units-1:0]         s_axis_res_tready,
  input  wire [Units*OutW-1:0]    s_axis_res_tdata,
  input  wire [Units*16-1:0]      s_axis_res_tuser,
  input  wire [Units-1:0]         s_axis_res_tlast,

  // To the clients.
  output wire [Clients-1:0]       m_axis_res_tvalid,
  input  wire [Clients-1:0]       m_axis_res_tready,
  output wire [Clients*OutW-1:0]  m_axis_res_tdata,
  output wire [Clients*16-1:0]    m_axis_res_tuser,
  output wire [Clients-1:0]       m_axis_res_tlast
);
  generate
    if (Clients < 1 || Clients > 255) begin : g_bad_clients
      initial begin
        $display("%%Error: pool_arbiter: Clients must lie in 1..255");
        $finish;
      end
    end
    if (Units < 1 || Units > 255) begin : g_bad_units
      initial begin
        $display("%%Error: pool_arbiter: Units must lie in 1..255");
        $finish;
      end
    end
    if (Depth < 1 || Depth > 255) begin : g_bad_depth
      initial begin
        $display("%%Error: pool_arbiter: Depth must lie in 1..255");
        $finish;
      end
    end
  endgenerate

  // Index and count widths: only as wide as needed, the area is the point.
  localparam integer CIW = (Clients > 1) ? $clog2(Clients) : 1;  // client index
  localparam integer UIW = (Units > 1) ? $clog2(Units) : 1;      // unit index
  localparam integer OW  = $clog2(Depth + 1);                    // 0..Depth
  localparam [31:0]  Depth32   = Depth;
  localparam [OW-1:0] DepthO   = Depth32[OW-1:0];
  localparam [31:0]  LastC32   = Clients - 1;
  localparam [CIW-1:0] LastClient = LastC32[CIW-1:0];

  // --- state -----------------------------------------------------------------
  reg  [Units-1:0]       busy_q;    // a granted request waits on unit k's channel
  reg  [Units*CIW-1:0]   who_q;     // ... and comes from this client
  reg  [CIW-1:0]         last_q;    // the client granted last (round robin)
  reg  [Units*OW-1:0]    occ_q;     // in flight on unit k (granted, not delivered)
  reg  [Units*Depth*CIW-1:0] own_q; // unit k's owners in acceptance order, entry 0 first
  reg  [Units-1:0]       held_q;    // unit k's result was visible and not taken at the last edge
  reg  [Units-1:0]       taken_q;   // unit k's result was taken at the last edge
  reg  [Units*Units-1:0] older_q;   // [j*Units+k]: j's visible result arrived before k's

  // --- grant -----------------------------------------------------------------
  // A client is pending when its TVALID is visible and no unit holds its beat.
  reg  [Clients-1:0] bound;
  integer bi, bk;
  always @* begin
    bound = {Clients{1'b0}};
    for (bi = 0; bi < Clients; bi = bi + 1)
      for (bk = 0; bk < Units; bk = bk + 1)
        if (busy_q[bk] && who_q[bk*CIW +: CIW] == bi[CIW-1:0]) bound[bi] = 1'b1;
  end
  wire [Clients-1:0] pending = s_axis_req_tvalid & ~bound;

  // Load seen by a grant at this edge; room for one or two more grants.
  wire [Units*OW-1:0] load;
  wire [Units-1:0]    room1, room2;
  genvar k;
  generate
    for (k = 0; k < Units; k = k + 1) begin : g_load
      wire [OW-1:0] occ = occ_q[k*OW +: OW];
      assign load[k*OW +: OW] = occ - {{(OW-1){1'b0}}, s_axis_res_tvalid[k]};
      assign room1[k] = (occ < DepthO);
      assign room2[k] = ({1'b0, occ} + {{OW{1'b0}}, 1'b1} < {1'b0, DepthO});
    end
  endgenerate

  // Free at this edge for the first round: idle, or its request taken now.
  wire [Units-1:0] free1 = (~busy_q | m_axis_req_tready) & room1;

  // The two rounds (the TLM's grant loop before and after the END_REQs that
  // the first round's grants get at once). Greedy, as the TLM: each grant
  // takes the least loaded free unit and the next pending client after the
  // last granted one.
  reg  [Units-1:0]     g1v, g2v;    // unit k got a grant in round 1 / 2
  reg  [Units*CIW-1:0] g1c, g2c;    // ... from this client
  reg  [CIW-1:0]       ptr;         // round-robin pointer after both rounds
  reg  [Clients-1:0]   pend;
  reg  [Units-1:0]     avail;
  reg                  fu, fc;
  reg  [UIW-1:0]       bu;
  reg  [OW-1:0]        bl;
  reg  [CIW-1:0]       bc;
  integer r, g, u, c;
  always @* begin
    g1v = {Units{1'b0}};
    g2v = {Units{1'b0}};
    g1c = {(Units*CIW){1'b0}};
    g2c = {(Units*CIW){1'b0}};
    pend  = pending;
    ptr   = last_q;
    avail = free1;
    fu = 1'b0; fc = 1'b0; bu = {UIW{1'b0}}; bl = {OW{1'b0}}; bc = {CIW{1'b0}};
    for (r = 0; r < 2; r = r + 1) begin
      // Round 2's free units: idle ones that took their round-1 grant now.
      if (r == 1) avail = ~busy_q & g1v & m_axis_req_tready & room2;
      for (g = 0; g < Units; g = g + 1) begin
        fu = 1'b0; bu = {UIW{1'b0}}; bl = {OW{1'b0}};
        for (u = 0; u < Units; u = u + 1) begin
          if (avail[u] && (!fu || load[u*OW +: OW] < bl)) begin
            fu = 1'b1;
            bu = u[UIW-1:0];
            bl = load[u*OW +: OW];
          end
        end
        // Lowest pending client above ptr, else the lowest at or below it.
        fc = 1'b0; bc = {CIW{1'b0}};
        for (c = Clients - 1; c >= 0; c = c - 1) begin
          if (pend[c] && c[CIW-1:0] <= ptr) begin fc = 1'b1; bc = c[CIW-1:0]; end
        end
        for (c = Clients - 1; c >= 0; c = c - 1) begin
          if (pend[c] && c[CIW-1:0] > ptr) begin fc = 1'b1; bc = c[CIW-1:0]; end
        end
        if (fu && fc) begin
          for (u = 0; u < Units; u = u + 1) begin
            if (bu == u[UIW-1:0]) begin
              avail[u] = 1'b0;
              if (r == 0) begin g1v[u] = 1'b1; g1c[u*CIW +: CIW] = bc; end
              else        begin g2v[u] = 1'b1; g2c[u*CIW +: CIW] = bc; end
            end
          end
          for (c = 0; c < Clients; c = c + 1) begin
            if (bc == c[CIW-1:0]) pend[c] = 1'b0;
          end
          ptr = bc;
        end
      end
    end
  end

  // What each unit's request channel carries: its committed request, or a
  // first-round grant if it was idle.
  wire [Units-1:0]     present_new = ~busy_q & g1v;
  wire [Units*CIW-1:0] src;          // client on unit k's request channel
  wire [Units-1:0]     req_hs;       // unit k takes a request at this edge
  generate
    for (k = 0; k < Units; k = k + 1) begin : g_req
      assign src[k*CIW +: CIW] = busy_q[k] ? who_q[k*CIW +: CIW] : g1c[k*CIW +: CIW];
      assign m_axis_req_tvalid[k] = busy_q[k] | present_new[k];
      assign req_hs[k] = m_axis_req_tvalid[k] & m_axis_req_tready[k];

      // Client-to-unit multiplexer (the interconnect).
      reg [InW-1:0] d;
      reg [15:0]    us;
      reg           la;
      integer m;
      // TDATA is don't-care without TVALID: the default is client 0's beat,
      // not zero, so the multiplexer needs no gating.
      always @* begin
        d  = s_axis_req_tdata[0 +: InW];
        us = s_axis_req_tuser[0 +: 16];
        la = s_axis_req_tlast[0];
        for (m = 1; m < Clients; m = m + 1) begin
          if (src[k*CIW +: CIW] == m[CIW-1:0]) begin
            d  = s_axis_req_tdata[m*InW +: InW];
            us = s_axis_req_tuser[m*16 +: 16];
            la = s_axis_req_tlast[m];
          end
        end
      end
      assign m_axis_req_tdata[k*InW +: InW] = d;
      assign m_axis_req_tuser[k*16 +: 16]   = us;
      assign m_axis_req_tlast[k]            = la;
    end
  endgenerate

  // A client's request is taken when the unit carrying it takes it.
  reg [Clients-1:0] cready;
  integer ci, ck;
  always @* begin
    cready = {Clients{1'b0}};
    for (ci = 0; ci < Clients; ci = ci + 1)
      for (ck = 0; ck < Units; ck = ck + 1)
        if (req_hs[ck] && src[ck*CIW +: CIW] == ci[CIW-1:0]) cready[ci] = 1'b1;
  end
  assign s_axis_req_tready = cready;

  // --- results ---------------------------------------------------------------
  wire [Units-1:0] vis = s_axis_res_tvalid;
  wire [Units*CIW-1:0] owner;   // head of unit k's owner queue
  generate
    for (k = 0; k < Units; k = k + 1) begin : g_owner
      assign owner[k*CIW +: CIW] = own_q[k*Depth*CIW +: CIW];
    end
  endgenerate

  // prec[j*Units+k]: j's visible result goes before k's (for j != k, both
  // visible): the older one, or among results showing first at this edge the
  // one whose unit was idle, then the lower index.
  reg [Units*Units-1:0] prec;
  integer bj, bk2;
  always @* begin
    for (bj = 0; bj < Units; bj = bj + 1)
      for (bk2 = 0; bk2 < Units; bk2 = bk2 + 1)
        if (bj == bk2) prec[bj*Units + bk2] = 1'b0;
        else begin
          if (held_q[bj] && held_q[bk2])       prec[bj*Units + bk2] = older_q[bj*Units + bk2];
          else if (held_q[bj])                 prec[bj*Units + bk2] = 1'b1;
          else if (held_q[bk2])                prec[bj*Units + bk2] = 1'b0;
          else if (taken_q[bj] != taken_q[bk2]) prec[bj*Units + bk2] = ~taken_q[bj];
          else                                 prec[bj*Units + bk2] = (bj < bk2);
        end
  end

  // first[k]: unit k's result is its owner's oldest one (the one it sees).
  reg [Units-1:0] first;
  integer fj, fk;
  always @* begin
    for (fk = 0; fk < Units; fk = fk + 1) begin
      first[fk] = vis[fk];
      for (fj = 0; fj < Units; fj = fj + 1)
        if (fj != fk && vis[fj] && owner[fj*CIW +: CIW] == owner[fk*CIW +: CIW] && prec[fj*Units + fk])
          first[fk] = 1'b0;
    end
  end

  // Unit-to-client multiplexer; a result is taken when its client takes it.
  // A client's TDATA, TUSER and TLAST come from the unit it would take from
  // (unit 0 while it has none: don't-care without TVALID, no gating).
  reg [Clients-1:0]      r_valid;
  reg [Clients*UIW-1:0]  r_sel;
  reg [Units-1:0]        r_ready;
  integer ri, rk;
  always @* begin
    r_valid = {Clients{1'b0}};
    r_sel   = {(Clients*UIW){1'b0}};
    r_ready = {Units{1'b0}};
    for (ri = 0; ri < Clients; ri = ri + 1)
      for (rk = 0; rk < Units; rk = rk + 1)
        if (first[rk] && owner[rk*CIW +: CIW] == ri[CIW-1:0]) begin
          r_valid[ri]             = 1'b1;
          r_sel[ri*UIW +: UIW]    = rk[UIW-1:0];
          r_ready[rk]             = m_axis_res_tready[ri];
        end
  end
  genvar ck2;
  generate
    for (ck2 = 0; ck2 < Clients; ck2 = ck2 + 1) begin : g_res
      reg [OutW-1:0] d;
      reg [15:0]     us;
      reg            la;
      integer m;
      always @* begin
        d  = s_axis_res_tdata[0 +: OutW];
        us = s_axis_res_tuser[0 +: 16];
        la = s_axis_res_tlast[0];
        for (m = 1; m < Units; m = m + 1) begin
          if (r_sel[ck2*UIW +: UIW] == m[UIW-1:0]) begin
            d  = s_axis_res_tdata[m*OutW +: OutW];
            us = s_axis_res_tuser[m*16 +: 16];
            la = s_axis_res_tlast[m];
          end
        end
      end
      assign m_axis_res_tdata[ck2*OutW +: OutW] = d;
      assign m_axis_res_tuser[ck2*16 +: 16]     = us;
      assign m_axis_res_tlast[ck2]              = la;
    end
  endgenerate
  assign m_axis_res_tvalid = r_valid;
  assign s_axis_res_tready = r_ready;
  wire [Units-1:0] res_hs = vis & r_ready;

  // --- registers -------------------------------------------------------------
  generate
    for (k = 0; k < Units; k = k + 1) begin : g_state
      integer qi;  // per unit: one driver per always block
      wire [OW-1:0] occ = occ_q[k*OW +: OW];
      // Where the grants of this edge enter the owner queue (after a pop).
      wire [OW-1:0] w1 = occ - {{(OW-1){1'b0}}, res_hs[k]};
      wire [OW-1:0] w2 = w1 + {{(OW-1){1'b0}}, g1v[k]};
      always @(posedge aclk) begin
        if (!aresetn) begin
          busy_q[k]                 <= 1'b0;
          who_q[k*CIW +: CIW]       <= {CIW{1'b0}};
          occ_q[k*OW +: OW]         <= {OW{1'b0}};
          own_q[k*Depth*CIW +: Depth*CIW] <= {(Depth*CIW){1'b0}};
          held_q[k]                 <= 1'b0;
          taken_q[k]                <= 1'b0;
        end else begin
          // The request channel: a grant not taken at once waits here.
          if (g2v[k]) begin
            busy_q[k]           <= 1'b1;
            who_q[k*CIW +: CIW] <= g2c[k*CIW +: CIW];
          end else if (g1v[k] && !(present_new[k] && m_axis_req_tready[k])) begin
            busy_q[k]           <= 1'b1;
            who_q[k*CIW +: CIW] <= g1c[k*CIW +: CIW];
          end else if (busy_q[k] && m_axis_req_tready[k]) begin
            busy_q[k]           <= 1'b0;
          end
          occ_q[k*OW +: OW] <= occ + {{(OW-1){1'b0}}, g1v[k]} + {{(OW-1){1'b0}}, g2v[k]}
                                   - {{(OW-1){1'b0}}, res_hs[k]};
          // Owner queue: pop the delivered head, push round 1 then round 2.
          if (res_hs[k]) begin
            for (qi = 0; qi < Depth - 1; qi = qi + 1)
              own_q[(k*Depth + qi)*CIW +: CIW] <= own_q[(k*Depth + qi + 1)*CIW +: CIW];
            own_q[(k*Depth + Depth - 1)*CIW +: CIW] <= {CIW{1'b0}};
          end
          for (qi = 0; qi < Depth; qi = qi + 1) begin
            if (g1v[k] && w1 == qi[OW-1:0]) own_q[(k*Depth + qi)*CIW +: CIW] <= g1c[k*CIW +: CIW];
            if (g2v[k] && w2 == qi[OW-1:0]) own_q[(k*Depth + qi)*CIW +: CIW] <= g2c[k*CIW +: CIW];
          end
          held_q[k]  <= vis[k] & ~res_hs[k];
          taken_q[k] <= res_hs[k];
        end
      end
    end
  endgenerate

  integer oi;
  always @(posedge aclk) begin
    if (!aresetn) begin
      last_q  <= LastClient;  // the first search starts at client 0, as the TLM's
      for (oi = 0; oi < Units * Units; oi = oi + 1) older_q[oi] <= 1'b0;
    end else begin
      last_q  <= ptr;
      older_q <= prec;        // only read while both results stay visible
    end
  end
`ifndef SYNTHESIS
  // Every output channel keeps the AXI4-Stream rules: a granted request stays
  // on its unit, a result on its client, until taken.
  genvar c_chk, u_chk;
  for (u_chk = 0; u_chk < Units; u_chk = u_chk + 1) begin : g_req_check
    axis_checker #(.DataWidth(InW), .UserWidth(16)) u_check (
      .aclk(aclk), .aresetn(aresetn), .tvalid(m_axis_req_tvalid[u_chk]), .tready(m_axis_req_tready[u_chk]),
      .tdata(m_axis_req_tdata[u_chk*InW +: InW]), .tuser(m_axis_req_tuser[u_chk*16 +: 16]),
      .tlast(m_axis_req_tlast[u_chk]));
  end
  for (c_chk = 0; c_chk < Clients; c_chk = c_chk + 1) begin : g_res_check
    axis_checker #(.DataWidth(OutW), .UserWidth(16)) u_check (
      .aclk(aclk), .aresetn(aresetn), .tvalid(m_axis_res_tvalid[c_chk]), .tready(m_axis_res_tready[c_chk]),
      .tdata(m_axis_res_tdata[c_chk*OutW +: OutW]), .tuser(m_axis_res_tuser[c_chk*16 +: 16]),
      .tlast(m_axis_res_tlast[c_chk]));
  end
`endif

endmodule

`default_nettype wire
