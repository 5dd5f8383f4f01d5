#include <cstdio>
int main() { std::puts("framesim: under construction"); return 0; }
