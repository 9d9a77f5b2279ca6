// neighbour_select's spatial-grid micro-architecture (rtl/src/neighbour_select.v
// instantiates it when GridBits > 0 and checks the parameters): the same
// lists as the all-pairs walk, bit for bit (tlm/golden/neighbour_select.cpp),
// from the pairs that can be in range only.
//
// Cells: the Q5.11 plane in 2^GridBits x 2^GridBits square cells of side
// 2^shift LSB, shift = max(ceil(log2(radius)), 16 - GridBits), 16 without a
// radius (one cell); robot j's cell is ((x + 2^15) >> shift, (y + 2^15) >>
// shift) (golden::grid_cell_shift, golden::grid_cell). A side is at least
// the radius, so every robot in range of robot i is in i's cell or one of
// the 8 around it.
//
// Loading (one beat per cycle): beat j is stored and pushed onto its cell's
// list: next[j] = head[cell], head[cell] = j (a per-cell valid bit says
// whether the list is empty; all are cleared when a packet's last result
// leaves). Walking, row by row, robot i = 0 .. n-1: a start cycle reads
// robot i and which of its 3 x 3 cells hold robots (cells off the grid are
// skipped), then one cycle per robot j in those cells (i itself included,
// dropped as the pair j = i), following each list and going on to the next
// cell in the cycle a list ends. So row i takes 1 + c_i cycles, c_i the
// robots in its 3 x 3 cells (golden::grid_row_pairs). Each pair goes
// through the all-pairs block's lane (neighbour_select_lane.v: three stages
// and the MaxNeighbours-entry insertion sorter); the lists do not visit j
// in id order, so the lane compares ids on equal distances.
//
// Timing, TLAST accepted at edge A, output always ready: robot i's beat is
// valid from edge A + 3 + R_i, R_i = sum over m <= i of (1 + c_m). A row
// whose last pair leaves the pipeline waits (everything freezes) only while
// the output register is full and not taken. The next packet is taken from
// the cycle after the last result was taken.
//
// Ports, TDATA fields and reset: as rtl/src/neighbour_select.v says.
`default_nettype none
`include "mrca_axis_widths.vh"

module neighbour_select_grid #(
  parameter integer NMax          = 16,  // robots per step, 2..65536
  parameter integer MaxNeighbours = 8,   // sorter entries, 1..8 (the table's id slots)
  parameter integer GridBits      = 4    // cells per side 2^GridBits, 1..6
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
  localparam integer OutWidth = NeighbourSelectNeighboursW;
  localparam integer DBits    = 33;                             // d2 < 2^33
  localparam integer RadW     = NeighbourSelectRobotNeighbourRadiusW;  // 15
  localparam integer PosW     = NeighbourSelectRobotXW;              // Q5.11
  localparam integer KW       = NeighbourSelectRobotMaxNeighboursW;  // 16
  localparam integer GB       = GridBits;                            // a cell coordinate
  localparam integer CellBits = 2 * GridBits;                        // a cell: {cx, cy}
  localparam integer Cells    = 1 << CellBits;

  localparam [CntBits-1:0] NFull    = NMax[CntBits-1:0];
  localparam [4:0]         MinShift = 5'd16 - GridBits[4:0];  // the grid covers the plane

  localparam StLoad = 1'b0;  // taking the robots of a packet, binning them
  localparam StRun  = 1'b1;  // walking the rows, results going out

  // ---------------------------------------------------------------- input
  wire [PosW-1:0]  in_x    = s_axis_robot_tdata[NeighbourSelectRobotXLsb +: PosW];
  wire [PosW-1:0]  in_y    = s_axis_robot_tdata[NeighbourSelectRobotYLsb +: PosW];
  wire [KW-1:0]    in_k    = s_axis_robot_tdata[NeighbourSelectRobotMaxNeighboursLsb +: KW];
  wire [RadW-1:0]  in_rad  = s_axis_robot_tdata[NeighbourSelectRobotNeighbourRadiusLsb +: RadW];
  wire             in_none = s_axis_robot_tdata[NeighbourSelectRobotRadiusNoneLsb];
  wire unused_in = ^{s_axis_robot_tdata, s_axis_robot_tuser};

  // The cell side's log2: the smallest power of two at least the radius,
  // never below MinShift; 16 (one cell) without a radius.
  function automatic [4:0] cell_shift;
    input [RadW-1:0] rad;
    input            none;
    integer s;
    reg     found;
    begin
      cell_shift = 5'd16;
      if (!none) begin
        found = 1'b0;
        for (s = 0; s < 16; s = s + 1) begin
          if (!found && ((17'd1 << s) >= {2'b00, rad})) begin
            cell_shift = s[4:0];
            found = 1'b1;
          end
        end
      end
      if (cell_shift < MinShift) cell_shift = MinShift;
    end
  endfunction

  // ---------------------------------------------------------------- control
  reg               state_q, state_d;
  reg [CntBits-1:0] load_cnt_q, load_cnt_d;  // beats of this packet so far
  reg               issuing_q, issuing_d;    // rows left to walk
  reg               start_q, start_d;        // the row's start cycle comes next
  reg               first_q, first_d;        // the next pair is the row's first
  reg [CntBits-1:0] wi_q, wi_d;              // the row's robot i
  reg [IdBits-1:0]  ptr_q, ptr_d;            // the robot j visited next
  reg [8:0]         mask_q, mask_d;          // the row's cells still to walk
  reg               s1_valid_q, s2_valid_q, s3_valid_q;
  reg               out_valid_q;
  reg [Cells-1:0]   head_v_q;                // the cell's list holds a robot

  // Packet data: written before it is read, so not reset.
  reg [PosW-1:0]   pos_x_m  [0:NMax-1];
  reg [PosW-1:0]   pos_y_m  [0:NMax-1];
  reg [GB-1:0]     cell_x_m [0:NMax-1];
  reg [GB-1:0]     cell_y_m [0:NMax-1];
  reg [IdBits-1:0] next_m   [0:NMax-1];      // the robot loaded before j into j's cell
  reg              next_v_m [0:NMax-1];      // ... if there was one
  reg [IdBits-1:0] head_m   [0:Cells-1];     // the last robot loaded into the cell
  reg [CntBits-1:0] n_q;                     // robots of the packet
  reg [KW-1:0]      k_q;
  reg [DBits-1:0]   limit_q;
  reg [4:0]         shift_q;                 // the cell side's log2
  reg [GB-1:0]      edge_q;                  // the last cell coordinate: 2^(16 - shift) - 1

  wire accept = s_axis_robot_tvalid && s_axis_robot_tready;
  wire store  = accept && (load_cnt_q != NFull);  // beats past NMax are dropped
  wire [2*RadW-1:0] rad_sq = in_rad * in_rad;     // radius^2, exact in 30 bits
  assign s_axis_robot_tready = (state_q == StLoad);

  wire [CntBits-1:0] n_last  = n_q - 1'b1;
  wire [IdBits-1:0]  load_id = load_cnt_q[IdBits-1:0];
  wire [IdBits-1:0]  wi_id   = wi_q[IdBits-1:0];

  // The beat's cell, with the packet's shift (the first beat's own).
  wire [4:0]    cur_shift = (load_cnt_q == {CntBits{1'b0}}) ? cell_shift(in_rad, in_none) : shift_q;
  wire [15:0]   in_ux = {~in_x[15], in_x[14:0]} >> cur_shift;  // x + 2^15, unsigned
  wire [15:0]   in_uy = {~in_y[15], in_y[14:0]} >> cur_shift;
  wire [GB-1:0] in_cx = in_ux[GB-1:0];
  wire [GB-1:0] in_cy = in_uy[GB-1:0];
  wire [CellBits-1:0] in_cell = {in_cx, in_cy};
  wire unused_cell = ^{in_ux, in_uy};  // the bits above GB are 0 (shift >= 16 - GridBits)

  // A row waits only while the output register cannot take its result.
  reg  s3_last_q;
  wire out_en   = !out_valid_q || m_axis_neighbours_tready;
  wire finished = s3_valid_q && s3_last_q;
  wire adv      = !finished || out_en;
  wire out_load = adv && finished;
  reg  out_last_q;
  wire out_take = out_valid_q && m_axis_neighbours_tready;
  wire packet_done = out_take && out_last_q;  // the next packet starts from empty cells

  // ---------------------------------------------------------------- the walk
  // Robot i's cell: read in the start cycle, then held.
  reg  [GB-1:0] cxi_q, cyi_q;
  wire [GB-1:0] cxi = start_q ? cell_x_m[wi_id] : cxi_q;
  wire [GB-1:0] cyi = start_q ? cell_y_m[wi_id] : cyi_q;

  // The 3 x 3 cells, slot s = 3 (ox + 1) + (oy + 1); in the start cycle,
  // which are on the grid and hold robots (the centre always: robot i).
  wire [8:0]            around;
  wire [CellBits*9-1:0] slot_cell;
  genvar sl;
  generate
    for (sl = 0; sl < 9; sl = sl + 1) begin : g_around
      localparam integer OX = sl / 3;  // 0, 1, 2: -1, 0, +1
      localparam integer OY = sl % 3;
      wire on_x = (OX == 0) ? (cxi != {GB{1'b0}}) : (OX == 2) ? (cxi != edge_q) : 1'b1;
      wire on_y = (OY == 0) ? (cyi != {GB{1'b0}}) : (OY == 2) ? (cyi != edge_q) : 1'b1;
      localparam [GB-1:0] One = 1;  // modulo 2^GB; off-grid cells are masked
      wire [GB-1:0] cx = (OX == 0) ? cxi - One : (OX == 2) ? cxi + One : cxi;
      wire [GB-1:0] cy = (OY == 0) ? cyi - One : (OY == 2) ? cyi + One : cyi;
      assign slot_cell[CellBits*sl +: CellBits] = {cx, cy};
      assign around[sl] = on_x && on_y && head_v_q[{cx, cy}];
    end
  endgenerate

  // The next cell to walk: the first of the row's (start) or of those left.
  wire [8:0] pick     = start_q ? around : mask_q;
  wire [8:0] pick_one = pick & (~pick + 9'd1);
  wire [8:0] rest     = pick & ~pick_one;
  reg  [CellBits-1:0] walk_cell;
  integer wc;
  always @* begin
    walk_cell = {CellBits{1'b0}};
    for (wc = 0; wc < 9; wc = wc + 1)
      if (pick_one[wc]) walk_cell = slot_cell[CellBits*wc +: CellBits];
  end

  // One read port each: head (the beat's cell while loading, the walk's
  // cell after), positions (robot i in the start cycle, robot j after).
  wire [CellBits-1:0] head_addr = (state_q == StLoad) ? in_cell : walk_cell;
  wire [IdBits-1:0]   head_rd   = head_m[head_addr];
  wire [IdBits-1:0]   pos_addr  = start_q ? wi_id : ptr_q;
  wire [PosW-1:0]     x_rd      = pos_x_m[pos_addr];
  wire [PosW-1:0]     y_rd      = pos_y_m[pos_addr];
  wire [IdBits-1:0]   next_rd   = next_m[ptr_q];
  wire                next_vrd  = next_v_m[ptr_q];

  wire visit    = issuing_q && !start_q;             // a pair (i, ptr) this cycle
  wire row_last = !next_vrd && (mask_q == 9'd0);     // ... and it is the row's last

  always @* begin
    state_d    = state_q;
    load_cnt_d = load_cnt_q;
    issuing_d  = issuing_q;
    start_d    = start_q;
    first_d    = first_q;
    wi_d       = wi_q;
    ptr_d      = ptr_q;
    mask_d     = mask_q;
    case (state_q)
      StLoad: begin
        if (accept) begin
          if (load_cnt_q != NFull) load_cnt_d = load_cnt_q + 1'b1;
          if (s_axis_robot_tlast) begin
            state_d    = StRun;
            load_cnt_d = {CntBits{1'b0}};
            issuing_d  = 1'b1;
            start_d    = 1'b1;
            wi_d       = {CntBits{1'b0}};
          end
        end
      end
      default: begin
        if (adv && issuing_q) begin
          if (start_q) begin
            start_d = 1'b0;
            first_d = 1'b1;
            ptr_d   = head_rd;
            mask_d  = rest;
          end else begin
            first_d = 1'b0;
            if (next_vrd) begin
              ptr_d = next_rd;
            end else if (mask_q != 9'd0) begin
              ptr_d  = head_rd;
              mask_d = rest;
            end else if (wi_q == n_last) begin
              issuing_d = 1'b0;
            end else begin
              wi_d    = wi_q + 1'b1;
              start_d = 1'b1;
            end
          end
        end
        if (packet_done) state_d = StLoad;
      end
    endcase
  end

  always @(posedge aclk) begin
    if (!aresetn) begin
      state_q    <= StLoad;
      load_cnt_q <= {CntBits{1'b0}};
      issuing_q  <= 1'b0;
      start_q    <= 1'b0;
      first_q    <= 1'b0;
      wi_q       <= {CntBits{1'b0}};
      ptr_q      <= {IdBits{1'b0}};
      mask_q     <= 9'd0;
    end else begin
      state_q    <= state_d;
      load_cnt_q <= load_cnt_d;
      issuing_q  <= issuing_d;
      start_q    <= start_d;
      first_q    <= first_d;
      wi_q       <= wi_d;
      ptr_q      <= ptr_d;
      mask_q     <= mask_d;
    end
  end

  // The cells' valid bits: set as robots load, cleared for the next packet.
  always @(posedge aclk) begin
    if (!aresetn || packet_done) head_v_q <= {Cells{1'b0}};
    else if (store) head_v_q[in_cell] <= 1'b1;
  end

  // Robots, their cells and lists, and the packet's parameters.
  always @(posedge aclk) begin
    if (store) begin
      pos_x_m[load_id]  <= in_x;
      pos_y_m[load_id]  <= in_y;
      cell_x_m[load_id] <= in_cx;
      cell_y_m[load_id] <= in_cy;
      next_m[load_id]   <= head_rd;
      next_v_m[load_id] <= head_v_q[in_cell];
      head_m[in_cell]   <= load_id;
    end
    if (accept && load_cnt_q == {CntBits{1'b0}}) begin
      k_q     <= in_k;
      limit_q <= in_none ? {DBits{1'b1}} : {{(DBits-2*RadW){1'b0}}, rad_sq};
      shift_q <= cur_shift;
      edge_q  <= {GB{1'b1}} >> (cur_shift - MinShift);
    end
    if (accept && s_axis_robot_tlast) n_q <= (load_cnt_q == NFull) ? NFull : load_cnt_q + 1'b1;
  end

  // Robot i, from the start cycle's read.
  reg [PosW-1:0] xi_q, yi_q;
  always @(posedge aclk) begin
    if (adv && issuing_q && start_q) begin
      xi_q  <= x_rd;
      yi_q  <= y_rd;
      cxi_q <= cxi;
      cyi_q <= cyi;
    end
  end

  // ---------------------------------------------------------------- pairs
  // The row's bookkeeping, beside the lane's three stages.
  reg [IdBits-1:0]  s1_j_q, s2_j_q, s3_j_q;
  reg [CntBits-1:0] s1_i_q, s2_i_q, s3_i_q;
  reg               s1_first_q, s1_last_q, s2_first_q, s2_last_q, s3_first_q;

  always @(posedge aclk) begin
    if (!aresetn) begin
      s1_valid_q <= 1'b0;
      s2_valid_q <= 1'b0;
      s3_valid_q <= 1'b0;
    end else if (adv) begin
      s1_valid_q <= visit;
      s2_valid_q <= s1_valid_q;
      s3_valid_q <= s2_valid_q;
    end
  end

  always @(posedge aclk) begin
    if (adv) begin
      s1_i_q     <= wi_q;
      s1_j_q     <= ptr_q;
      s1_first_q <= first_q;
      s1_last_q  <= row_last;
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


  wire [OutWidth-1:0] result;
  wire                row_act;  // always 1: the grid walks robot i's own row
  neighbour_select_lane #(
    .MaxNeighbours(MaxNeighbours),
    .IdBits       (IdBits),
    .IdOrder      (1)  // the cell lists are not in id order
  ) u_lane (
    .aclk     (aclk),
    .aresetn  (aresetn),
    .adv      (adv),
    .xi       (xi_q),
    .yi       (yi_q),
    .xj       (x_rd),
    .yj       (y_rd),
    .pair_act (1'b1),
    .pair_self(ptr_q == wi_id),
    .limit    (limit_q),
    .s3_valid (s3_valid_q),
    .s3_first (s3_first_q),
    .s3_j     (s3_j_q),
    .k        (k_q),
    .row_act  (row_act),
    .result   (result)
  );
  wire unused_act = row_act;

  // ---------------------------------------------------------------- output
  reg [OutWidth-1:0] out_data_q;
  reg [15:0]         out_user_q;
  always @(posedge aclk) begin
    if (out_load) begin
      out_data_q <= result;
      out_user_q <= {{(16-CntBits){1'b0}}, s3_i_q};
      out_last_q <= (s3_i_q == n_last);
    end
  end

  always @(posedge aclk) begin
    if (!aresetn) out_valid_q <= 1'b0;
    else if (out_load) out_valid_q <= 1'b1;
    else if (out_take) out_valid_q <= 1'b0;
  end

  assign m_axis_neighbours_tvalid = out_valid_q;
  assign m_axis_neighbours_tdata  = out_data_q;
  assign m_axis_neighbours_tuser  = out_user_q;
  assign m_axis_neighbours_tlast  = out_last_q;

endmodule

`default_nettype wire
