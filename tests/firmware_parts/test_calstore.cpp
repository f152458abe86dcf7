// SPDX-License-Identifier: MIT
// The EEPROM calibration slots' pure part (firmware/app/fw_calstore.h): the format, its CRC, what a damaged slot
// decodes to, and which slot is the newest across the sequence number's wrap.
#include <gtest/gtest.h>

#include <cstdint>
#include <cstring>
#include <vector>

extern "C" {
#include "fw_calstore.h"
}

namespace {

using Slot = std::vector<std::uint8_t>;

dr_cal_params_t sample_params() {
    dr_cal_params_t p{};
    p.mouse[0] = {102784u, 101952u, 35791394u};
    p.mouse[1] = {102400u, 102656u, 4259842731u};
    p.unit_cpi = 400u;
    p.pair_yaw_bam32 = 0x01020304u;
    return p;
}

Slot encode(std::uint16_t seq, std::uint8_t kind, const dr_cal_params_t& p, std::uint16_t d) {
    Slot s(FW_CALSTORE_SLOT_BYTES, 0xEE);
    fw_calstore_encode(s.data(), seq, kind, &p, d);
    return s;
}

fw_calstore_status_t decode(const Slot& s, std::uint16_t* seq, std::uint8_t* kind, fw_cmd_t* out) {
    return fw_calstore_decode(s.data(), seq, kind, out);
}

}  // namespace

TEST(FwCalstore, Crc16IsCcittFalse) {
    const char* check = "123456789";
    EXPECT_EQ(fw_calstore_crc16(reinterpret_cast<const std::uint8_t*>(check), 9), 0x29B1u);  // the catalogue's check
    EXPECT_EQ(fw_calstore_crc16(nullptr, 0), 0xFFFFu);
}

TEST(FwCalstore, SlotsArePageAlignedAndFitTheirPage) {
    EXPECT_EQ(fw_calstore_addr(0), 0x0000u);
    EXPECT_EQ(fw_calstore_addr(1), 0x0040u);
    EXPECT_LE(FW_CALSTORE_SLOT_BYTES, FW_EE_PAGE_BYTES);  // one page write, no wrap
    EXPECT_NE(fw_calstore_addr(0) / FW_EE_PAGE_BYTES, fw_calstore_addr(1) / FW_EE_PAGE_BYTES);
}

TEST(FwCalstore, EncodeThenDecodeGivesTheCalibrationBack) {
    const dr_cal_params_t p = sample_params();
    const Slot s = encode(0xBEEF, FW_CALSTORE_KIND_SET, p, 1650);
    // The layout of the header comment: format, seq little-endian, kind, the fields, the CRC.
    EXPECT_EQ(s[0], FW_CALSTORE_FORMAT);
    EXPECT_EQ(s[1], 0xEF);
    EXPECT_EQ(s[2], 0xBE);
    EXPECT_EQ(s[3], FW_CALSTORE_KIND_SET);
    EXPECT_EQ(s[4], 102784u & 0xFF);
    EXPECT_EQ(s[28], 400u & 0xFF);
    EXPECT_EQ(s[34], 1650u & 0xFF);
    EXPECT_EQ(s[35], 1650u >> 8);
    const std::uint16_t crc = fw_calstore_crc16(s.data(), 36);
    EXPECT_EQ(s[36], crc & 0xFF);
    EXPECT_EQ(s[37], crc >> 8);
    std::uint16_t seq = 0;
    std::uint8_t kind = 9;
    fw_cmd_t out{};
    ASSERT_EQ(decode(s, &seq, &kind, &out), FW_CALSTORE_OK);
    EXPECT_EQ(seq, 0xBEEF);
    EXPECT_EQ(kind, FW_CALSTORE_KIND_SET);
    EXPECT_EQ(out.verb, FW_CMD_SET);
    EXPECT_EQ(out.baseline_counts, 1650u);
    EXPECT_EQ(std::memcmp(&out.params.mouse, &p.mouse, sizeof p.mouse), 0);
    EXPECT_EQ(out.params.unit_cpi, 400u);
    EXPECT_EQ(out.params.pair_yaw_bam32, 0x01020304u);
    dr_cal_t want{};
    ASSERT_EQ(dr_cal_init(&want, &p), DR_CAL_OK);
    EXPECT_EQ(std::memcmp(&out.cal, &want, sizeof want), 0);  // the matrix a set command would use
}

TEST(FwCalstore, AClearRecordHoldsNoFields) {
    const Slot s = encode(7, FW_CALSTORE_KIND_DEFAULT, sample_params(), 1650);
    for (std::size_t i = 4; i < 36; ++i) EXPECT_EQ(s[i], 0u) << i;
    std::uint16_t seq = 0;
    std::uint8_t kind = 9;
    fw_cmd_t out{};
    out.verb = FW_CMD_GET;
    ASSERT_EQ(decode(s, &seq, &kind, &out), FW_CALSTORE_OK);
    EXPECT_EQ(seq, 7u);
    EXPECT_EQ(kind, FW_CALSTORE_KIND_DEFAULT);
    EXPECT_EQ(out.verb, FW_CMD_GET);  // untouched
}

TEST(FwCalstore, EveryDamagedByteAndEveryCutIsRefused) {
    const Slot good = encode(42, FW_CALSTORE_KIND_SET, sample_params(), 1650);
    std::uint16_t seq = 0;
    std::uint8_t kind = 0;
    fw_cmd_t out{};
    // Every bit of every byte flipped, and every byte replaced by each other value: never OK (a CRC-16 finds every
    // burst of up to 16 bits; byte 0 and the kind are checked before it).
    for (std::size_t i = 0; i < good.size(); ++i) {
        for (int v = 0; v < 256; ++v) {
            if (v == good[i]) continue;
            Slot bad = good;
            bad[i] = static_cast<std::uint8_t>(v);
            ASSERT_NE(decode(bad, &seq, &kind, &out), FW_CALSTORE_OK) << "byte " << i << " = " << v;
        }
    }
    // The first k bytes of the new slot over an erased page (0xFF) or over an older slot's bytes (a write cycle cut
    // part way, as the cells might be left): neither whole slot is valid unless it is one of the two.
    const Slot older = encode(41, FW_CALSTORE_KIND_SET, sample_params(), 1700);
    for (std::size_t k = 0; k < good.size(); ++k) {
        Slot blank_rest(good.size(), 0xFF), older_rest = older;
        std::copy(good.begin(), good.begin() + static_cast<long>(k), blank_rest.begin());
        std::copy(good.begin(), good.begin() + static_cast<long>(k), older_rest.begin());
        EXPECT_NE(decode(blank_rest, &seq, &kind, &out), FW_CALSTORE_OK) << k;
        if (older_rest != older) {
            EXPECT_NE(decode(older_rest, &seq, &kind, &out), FW_CALSTORE_OK) << k;
        }
    }
}

TEST(FwCalstore, StatusesNameWhatIsWrong) {
    std::uint16_t seq = 0;
    std::uint8_t kind = 0;
    fw_cmd_t out{};
    EXPECT_EQ(decode(Slot(FW_CALSTORE_SLOT_BYTES, 0xFF), &seq, &kind, &out), FW_CALSTORE_E_BLANK);
    Slot s = encode(1, FW_CALSTORE_KIND_SET, sample_params(), 1650);
    s[0] = 0x00;
    EXPECT_EQ(decode(s, &seq, &kind, &out), FW_CALSTORE_E_FORMAT);
    s = encode(1, 2u, sample_params(), 1650);  // an unknown kind, with a good CRC
    EXPECT_EQ(decode(s, &seq, &kind, &out), FW_CALSTORE_E_FORMAT);
    s = encode(1, FW_CALSTORE_KIND_SET, sample_params(), 1650);
    s[20] ^= 0x10;
    EXPECT_EQ(decode(s, &seq, &kind, &out), FW_CALSTORE_E_CRC);
    // Good CRCs around calibrations the core refuses: D below its minimum, a cpi of 0.
    EXPECT_EQ(decode(encode(1, FW_CALSTORE_KIND_SET, sample_params(), 15), &seq, &kind, &out), FW_CALSTORE_E_RANGE);
    dr_cal_params_t p = sample_params();
    p.mouse[1].cpi_y_q8 = 0;
    EXPECT_EQ(decode(encode(1, FW_CALSTORE_KIND_SET, p, 1650), &seq, &kind, &out), FW_CALSTORE_E_RANGE);
    p = sample_params();
    p.unit_cpi = 0;
    EXPECT_EQ(decode(encode(1, FW_CALSTORE_KIND_SET, p, 1650), &seq, &kind, &out), FW_CALSTORE_E_RANGE);
}

TEST(FwCalstore, TheNewestSlotIsAheadInSerialNumberOrderAcrossTheWrap) {
    EXPECT_EQ(fw_calstore_newest(0u, 0, 0), FW_CALSTORE_NONE);
    EXPECT_EQ(fw_calstore_newest(1u, 5, 900), 0u);  // only slot 0 valid, whatever slot 1's number
    EXPECT_EQ(fw_calstore_newest(2u, 900, 5), 1u);
    EXPECT_EQ(fw_calstore_newest(3u, 5, 6), 1u);
    EXPECT_EQ(fw_calstore_newest(3u, 6, 5), 0u);
    EXPECT_EQ(fw_calstore_newest(3u, 65535, 0), 1u);  // the wrap: 0 comes after 65535
    EXPECT_EQ(fw_calstore_newest(3u, 0, 65535), 0u);
    EXPECT_EQ(fw_calstore_newest(3u, 65534, 65535), 1u);
    EXPECT_EQ(fw_calstore_newest(3u, 7, 7), 0u);
    // Every pair one apart, as the writes leave them (the newer is always the one written last).
    for (std::uint32_t s = 0; s < 65536; ++s) {
        const auto a = static_cast<std::uint16_t>(s), b = static_cast<std::uint16_t>(s + 1);
        ASSERT_EQ(fw_calstore_newest(3u, a, b), 1u) << s;
        ASSERT_EQ(fw_calstore_newest(3u, b, a), 0u) << s;
    }
}
