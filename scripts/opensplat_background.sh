# Sourced by scripts/peer_opensplat.sh and scripts/peer_opensplat_capture.sh: the colour OpenSplat
# composites every render on while it trains (nerfstudio's default background, a constant it never
# optimises) and so the one its result must be scored on. Its PLY does not record it; scored on
# another colour, every pixel its splats leave partly transparent is wrong (house23, 500 steps:
# 12.48 dB held out on black, 16.49 dB on this colour). Override with OPENSPLAT_BACKGROUND=r,g,b.
export OPENSPLAT_BACKGROUND="${OPENSPLAT_BACKGROUND:-0.6130,0.0101,0.3984}"
