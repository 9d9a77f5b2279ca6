// neighbour_select's all-pairs micro-architecture (rtl/src/neighbour_select.v
// instantiates it when GridBits = 0 and checks the parameters): for every
// robot i of a step, the k nearest other robots within a radius, bit-exact
// with tlm/golden/neighbour_select.cpp:
//
//   dx = x_j - x_i, dy = y_j - y_i              (17 bits signed)
//   d2 = dx^2 + dy^2                            (33 bits unsigned, Q10.22 m^2)
//   in range: j != i and d2 <= limit            (the boundary is in range)
//   limit = radius^2 (30 bits), or 2^33 - 1 when radius_none
//   order: d2, then robot id; count = min(k, in range), k = 0: MaxNeighbours
//
// Micro-architecture (docs/rtl_neighbour_select.md): the robots of a step are
// one input packet (one beat per robot, TLAST on the last), stored in
// registers; then an all-pairs pipeline issues one j per cycle to Lanes
// distance lanes at once, lane l holding robot i = g Lanes + l of group g,
// through three stages (differences, squares, sum and range compare) into
// each lane's MaxNeighbours-entry insertion sorter (neighbour_select_lane.v,
// one instance per lane). Because j rises within
// a row, an equal distance never goes before an entry already held, which
// is the id tie-break for free. After j = n-1 each lane's sorter is its
// robot's result beat (TUSER = i, TLAST on robot n-1): lane 0 goes to the
// output register, lanes 1.. wait in hold registers and follow one a cycle.
//
// Timing, TLAST accepted at edge A, output always ready, G = ceil(n / Lanes):
// robot i = g Lanes + l's beat is valid from edge A + 3 + (g + 1) n + l. A
// finished group waits (the pipeline freezes) only while the output
// register cannot take its lane 0 or a held result is still waiting. The
// next packet is taken from the cycle after the last result was taken.
// Lanes = 1 is the one-pair-per-cycle pipeline: A + 3 + (i + 1) n.
//
// Ports, TDATA fields and reset: as rtl/src/neighbour_select.v says.
`default_nettype none
`include "mrca_axis_widths.vh"

module neighbour_select_pairs #(
  parameter integer NMax          = 16,  // robots per step, 2..65536
  parameter integer MaxNeighbours = 8,   // sorter entries, 1..8 (the table's id slots)
  parameter integer Lanes         = 1    // robots whose rows run at once, 1..64 (at most NMax)
) (
  input  wire                         aclk,
  input  wire                         aresetn,

  input  wire                         s_axis_robot_tvalid,
  output wire                         s_axis_robot_tready,
  input  wire [`MRCA_NEIGHBOUR_SELECT_ROBOT_W-1:0] s_axis_robot_tdata,
  input  wire [15:0]                  s_axis_robot_tuser,
  input  wire                         s_axis_robot_tlast,

  output wire                         m_axis_neighbours_tvalid,
  input  wire                         m_axis_neighbours_tready,
  output wire [`MRCA_NEIGHBOUR_SELECT_NEIGHBOURS_W-1:0] m_axis_neighbours_tdata,
  output wire [15:0]                  m_axis_neighbours_tuser,
  output wire                         m_axis_neighbours_tlast
);

`include "mrca_axis_fields.vh"

  localparam integer IdBits   = (NMax > 1) ? $clog2(NMax) : 1;  // a robot id
  localparam integer CntBits  = $clog2(NMax + 1);               // 0..NMax
  localparam integer WBits    = CntBits + 8;                    // i + Lanes + l without wrap
  localparam integer OutWidth = NeighbourSelectNeighboursW;
  localparam integer DBits    = 33;                             // d2 < 2^33
  localparam integer RadW     = NeighbourSelectRobotNeighbourRadiusW;  // 15
  localparam integer PosW     = NeighbourSelectRobotXW;              // Q5.11
  localparam integer KW       = NeighbourSelectRobotMaxNeighboursW;  // 16

  localparam [CntBits-1:0] NFull  = NMax[CntBits-1:0];
  localparam [WBits-1:0]   LanesW = Lanes[WBits-1:0];

  localparam StLoad = 1'b0;  // taking the robots of a packet
  localparam StRun  = 1'b1;  // pairs in flight, results going out

  // ---------------------------------------------------------------- input
  wire [PosW-1:0]  in_x    = s_axis_robot_tdata[NeighbourSelectRobotXLsb +: PosW];
  wire [PosW-1:0]  in_y    = s_axis_robot_tdata[NeighbourSelectRobotYLsb +: PosW];
  wire [KW-1:0]    in_k    = s_axis_robot_tdata[NeighbourSelectRobotMaxNeighboursLsb +: KW];
  wire [RadW-1:0]  in_rad  = s_axis_robot_tdata[NeighbourSelectRobotNeighbourRadiusLsb +: RadW];
  wire             in_none = s_axis_robot_tdata[NeighbourSelectRobotRadiusNoneLsb];
  // Pad and reserved bits, and TUSER (a robot's id is its place in the
  // packet), are not used.
  wire unused_in = ^{s_axis_robot_tdata, s_axis_robot_tuser};

  // ---------------------------------------------------------------- control
  reg               state_q, state_d;
  reg [CntBits-1:0] load_cnt_q, load_cnt_d;  // beats of this packet so far
  reg               issuing_q, issuing_d;    // pairs left to issue
  reg [CntBits-1:0] iss_i_q, iss_i_d;        // the group's first robot (lane 0)
  reg [CntBits-1:0] iss_j_q, iss_j_d;        // the j every lane takes next
  reg               s1_valid_q, s2_valid_q, s3_valid_q;
  reg               out_valid_q;

  // Packet data: loaded before use, so not reset.
  reg [PosW*NMax-1:0] pos_x_q, pos_y_q;
  reg [CntBits-1:0] n_q;                     // robots of the packet
  reg [KW-1:0]      k_q;
  reg [DBits-1:0]   limit_q;

  wire accept = s_axis_robot_tvalid && s_axis_robot_tready;
  wire [2*RadW-1:0] rad_sq = in_rad * in_rad;  // radius^2, exact in 30 bits
  assign s_axis_robot_tready = (state_q == StLoad);

  wire [CntBits-1:0] n_last = n_q - 1'b1;
  wire [WBits-1:0]   i_w    = {{(WBits-CntBits){1'b0}}, iss_i_q};
  wire [WBits-1:0]   j_w    = {{(WBits-CntBits){1'b0}}, iss_j_q};
  wire [WBits-1:0]   n_w    = {{(WBits-CntBits){1'b0}}, n_q};
  wire               last_group = (i_w + LanesW >= n_w);

  // A finished group waits while the output register cannot take its lane
  // 0 or a held lane still waits; nothing else stalls the pipeline.
  reg  s3_last_q;
  wire hold_busy;
  wire out_en   = !out_valid_q || m_axis_neighbours_tready;
  wire finished = s3_valid_q && s3_last_q;
  wire adv      = !finished || (out_en && !hold_busy);
  wire out_load = adv && finished;              // lane 0 -> output, lanes 1.. -> hold
  wire out_shift = !out_load && out_en && hold_busy;  // the next held lane -> output
  reg  out_last_q;
  wire out_take = out_valid_q && m_axis_neighbours_tready;
  wire group_step = adv && issuing_q && (iss_j_q == n_last);  // the row's last j issues

  always @* begin
    state_d    = state_q;
    load_cnt_d = load_cnt_q;
    issuing_d  = issuing_q;
    iss_i_d    = iss_i_q;
    iss_j_d    = iss_j_q;
    case (state_q)
      StLoad: begin
        if (accept) begin
          if (load_cnt_q != NFull) load_cnt_d = load_cnt_q + 1'b1;
          if (s_axis_robot_tlast) begin
            state_d    = StRun;
            load_cnt_d = {CntBits{1'b0}};
            issuing_d  = 1'b1;
            iss_i_d    = {CntBits{1'b0}};
            iss_j_d    = {CntBits{1'b0}};
          end
        end
      end
      default: begin
        if (adv && issuing_q) begin
          if (iss_j_q == n_last) begin
            iss_j_d = {CntBits{1'b0}};
            if (last_group) issuing_d = 1'b0;
            else iss_i_d = iss_i_q + LanesW[CntBits-1:0];
          end else begin
            iss_j_d = iss_j_q + 1'b1;
          end
        end
        if (out_take && out_last_q) state_d = StLoad;
      end
    endcase
  end

  always @(posedge aclk) begin
    if (!aresetn) begin
      state_q    <= StLoad;
      load_cnt_q <= {CntBits{1'b0}};
      issuing_q  <= 1'b0;
      iss_i_q    <= {CntBits{1'b0}};
      iss_j_q    <= {CntBits{1'b0}};
    end else begin
      state_q    <= state_d;
      load_cnt_q <= load_cnt_d;
      issuing_q  <= issuing_d;
      iss_i_q    <= iss_i_d;
      iss_j_q    <= iss_j_d;
    end
  end

  // Robot registers and the packet's parameters (from its first beat).
  integer r;
  always @(posedge aclk) begin
    if (accept) begin
      for (r = 0; r < NMax; r = r + 1) begin
        if (load_cnt_q == r[CntBits-1:0]) begin
          pos_x_q[PosW*r +: PosW] <= in_x;
          pos_y_q[PosW*r +: PosW] <= in_y;
        end
      end
      if (load_cnt_q == {CntBits{1'b0}}) begin
        k_q     <= in_k;
        limit_q <= in_none ? {DBits{1'b1}} : {{(DBits-2*RadW){1'b0}}, rad_sq};
      end
      if (s_axis_robot_tlast) n_q <= (load_cnt_q == NFull) ? NFull : load_cnt_q + 1'b1;
    end
  end

  // ---------------------------------------------------------------- pairs
  // Every lane reads the same robot j; lane l's own robot sits in its
  // registers (no NMax-way read per lane): taken from the packet's beat l,
  // and for the next group captured as j passes it in this group's row.
  wire [PosW-1:0] xj = pos_x_q[PosW*iss_j_q +: PosW];
  wire [PosW-1:0] yj = pos_y_q[PosW*iss_j_q +: PosW];

  // Shared pipeline state: the row's group, j and where j sits in the row.
  reg [IdBits-1:0]  s1_j_q, s2_j_q, s3_j_q;
  reg [CntBits-1:0] s1_i_q, s2_i_q, s3_i_q;
  reg               s1_first_q, s1_last_q, s2_first_q, s2_last_q, s3_first_q;

  always @(posedge aclk) begin
    if (!aresetn) begin
      s1_valid_q <= 1'b0;
      s2_valid_q <= 1'b0;
      s3_valid_q <= 1'b0;
    end else if (adv) begin
      s1_valid_q <= issuing_q;
      s2_valid_q <= s1_valid_q;
      s3_valid_q <= s2_valid_q;
    end
  end

  always @(posedge aclk) begin
    if (adv) begin
      s1_i_q     <= iss_i_q;
      s1_j_q     <= iss_j_q[IdBits-1:0];
      s1_first_q <= (iss_j_q == {CntBits{1'b0}});
      s1_last_q  <= (iss_j_q == n_last);
      s2_i_q     <= s1_i_q;
      s2_j_q     <= s1_j_q;
      s2_first_q <= s1_first_q;
      s2_last_q  <= s1_last_q;
      s3_i_q     <= s2_i_q;
      s3_j_q     <= s2_j_q;
      s3_first_q <= s2_first_q;
      s3_last_q  <= s2_last_q;
    end
  end

  // Each lane's result beat after the row's last j, and whether it has a robot.
  wire [OutWidth*Lanes-1:0] lane_result;
  wire [Lanes-1:0]          lane_active;   // in s3: robot s3_i + l exists
  wire [Lanes-1:0]          lane_lasti;    // in s3: robot s3_i + l is robot n - 1

  genvar ln;
  generate
    for (ln = 0; ln < Lanes; ln = ln + 1) begin : g_lane
      localparam [WBits-1:0] L = ln;
      // This lane's robot: current group and, captured as j passes, the next.
      reg [PosW-1:0] xi_q, yi_q, nx_q, ny_q;
      wire           next_here = (j_w == i_w + LanesW + L);
      always @(posedge aclk) begin
        if (accept && load_cnt_q == L[CntBits-1:0]) begin
          xi_q <= in_x;
          yi_q <= in_y;
        end else if (state_q == StRun && group_step && !last_group) begin
          xi_q <= next_here ? xj : nx_q;
          yi_q <= next_here ? yj : ny_q;
        end
        if (state_q == StRun && adv && issuing_q && next_here) begin
          nx_q <= xj;
          ny_q <= yj;
        end
      end

      neighbour_select_lane #(
        .MaxNeighbours(MaxNeighbours),
        .IdBits       (IdBits),
        .IdOrder      (0)  // j rises along a row: ties keep the held entry first
      ) u_lane (
        .aclk     (aclk),
        .aresetn  (aresetn),
        .adv      (adv),
        .xi       (xi_q),
        .yi       (yi_q),
        .xj       (xj),
        .yj       (yj),
        .pair_act (i_w + L < n_w),
        .pair_self(j_w == i_w + L),
        .limit    (limit_q),
        .s3_valid (s3_valid_q),
        .s3_first (s3_first_q),
        .s3_j     (s3_j_q),
        .k        (k_q),
        .row_act  (lane_active[ln]),
        .result   (lane_result[OutWidth*ln +: OutWidth])
      );
      assign lane_lasti[ln] = ({{(WBits-CntBits){1'b0}}, s3_i_q} + L == n_w - 1'b1);
    end
  endgenerate

  // ---------------------------------------------------------------- output
  reg                out_valid_d;
  reg [OutWidth-1:0] out_data_q;
  reg [15:0]         out_user_q;
  wire [15:0]        group_user = {{(16-CntBits){1'b0}}, s3_i_q};

  generate
    if (Lanes == 1) begin : g_no_hold
      assign hold_busy = 1'b0;
      always @(posedge aclk) begin
        if (out_load) begin
          out_data_q <= lane_result[0 +: OutWidth];
          out_user_q <= group_user;
          out_last_q <= lane_lasti[0];
        end
      end
    end else begin : g_hold
      // Lanes 1.. of the finished group, in lane order; valid bits a prefix.
      reg [Lanes-2:0]            hv_q;
      reg [OutWidth*(Lanes-1)-1:0] hd_q;
      reg [16*(Lanes-1)-1:0]     hu_q;
      reg [Lanes-2:0]            hl_q;
      assign hold_busy = hv_q[0];
      integer qv, qd;  // one loop variable per process
      // A shift moves every held lane one place towards the output.
      always @(posedge aclk) begin
        if (!aresetn) begin
          hv_q <= {(Lanes-1){1'b0}};
        end else if (out_load) begin
          hv_q <= lane_active[Lanes-1:1];
        end else if (out_shift) begin
          for (qv = 0; qv < Lanes - 2; qv = qv + 1) hv_q[qv] <= hv_q[qv+1];
          hv_q[Lanes-2] <= 1'b0;
        end
      end
      always @(posedge aclk) begin
        if (out_load) begin
          hd_q <= lane_result[OutWidth*Lanes-1:OutWidth];
          for (qd = 1; qd < Lanes; qd = qd + 1) hu_q[16*(qd-1) +: 16] <= group_user + qd[15:0];
          hl_q <= lane_lasti[Lanes-1:1];
        end else if (out_shift) begin
          for (qd = 0; qd < Lanes - 2; qd = qd + 1) begin
            hd_q[OutWidth*qd +: OutWidth] <= hd_q[OutWidth*(qd+1) +: OutWidth];
            hu_q[16*qd +: 16]             <= hu_q[16*(qd+1) +: 16];
            hl_q[qd]                     <= hl_q[qd+1];
          end
        end
      end
      always @(posedge aclk) begin
        if (out_load) begin
          out_data_q <= lane_result[0 +: OutWidth];
          out_user_q <= group_user;
          out_last_q <= lane_lasti[0];
        end else if (out_shift) begin
          out_data_q <= hd_q[0 +: OutWidth];
          out_user_q <= hu_q[0 +: 16];
          out_last_q <= hl_q[0];
        end
      end
    end
  endgenerate

  always @* begin
    out_valid_d = out_valid_q;
    if (out_load || out_shift) out_valid_d = 1'b1;
    else if (out_take) out_valid_d = 1'b0;
  end

  always @(posedge aclk) begin
    if (!aresetn) begin
      out_valid_q <= 1'b0;
    end else begin
      out_valid_q <= out_valid_d;
    end
  end

  wire unused_ids = ^{s1_j_q, s2_j_q, lane_active[0]};

  assign m_axis_neighbours_tvalid = out_valid_q;
  assign m_axis_neighbours_tdata  = out_data_q;
  assign m_axis_neighbours_tuser  = out_user_q;
  assign m_axis_neighbours_tlast  = out_last_q;

endmodule

`default_nettype wire
