// n / d for a divisor known only at dispatch time (runtime/fastdiv.h makes the multiplier
// and shifts): CPU drivers run integer division lane by lane, a multiply vectorises.
uint fast_div(uint n, uint multiplier, uint shifts) {
  uint hi, lo;
  umulExtended(n, multiplier, hi, lo);
  return (hi + ((n - hi) >> (shifts & 255u))) >> (shifts >> 8);
}
