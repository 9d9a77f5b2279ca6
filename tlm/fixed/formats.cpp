#include "tlm/fixed/formats.hpp"

#include <algorithm>

namespace mrca::fixed {

std::string to_string(Wide v) {
    if (v == 0) return "0";
    const bool negative = v < 0;
    // Work on the magnitude as unsigned, so the most negative value is safe.
    unsigned __int128 m = negative ? static_cast<unsigned __int128>(-(v + 1)) + 1
                                   : static_cast<unsigned __int128>(v);
    std::string digits;
    while (m != 0) {
        digits.push_back(static_cast<char>('0' + static_cast<int>(m % 10)));
        m /= 10;
    }
    if (negative) digits.push_back('-');
    std::reverse(digits.begin(), digits.end());
    return digits;
}

}  // namespace mrca::fixed
