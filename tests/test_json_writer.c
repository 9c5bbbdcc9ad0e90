/*
 * test_json_writer.c - json.h, the one JSON writer: strings escaped one
 * way to a FILE and to a strbuf alike (quotes, backslash, control
 * characters and DEL as \u00XX), valid UTF-8 kept byte for byte, a byte
 * that starts no valid sequence (a stray continuation byte, an overlong
 * form, a surrogate, a code point above U+10FFFF, a cut sequence) written
 * as U+FFFD, so that the output is valid UTF-8; numbers the shortest text
 * that reads back (null when not finite).
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "json.h"
#include "strbuf.h"
#include "testutil.h"

/* s through both writers: they must agree; the result. */
static char *both(const char *s)
{
	static char out[1024];
	char *mem = NULL;
	size_t len = 0;
	strbuf b = { 0 };
	FILE *f = open_memstream(&mem, &len);

	assert_non_null(f);
	json_fstr(f, s);
	assert_int_equal(fclose(f), 0);
	json_bstr(&b, s);
	assert_false(b.oom);
	assert_string_equal(mem, b.s ? b.s : "");
	snprintf(out, sizeof out, "%s", mem);
	free(mem);
	free(b.s);
	return out;
}

static void test_escapes(void **state)
{
	(void)state;
	assert_string_equal(both(""), "\"\"");
	assert_string_equal(both("fig3-4-abs"), "\"fig3-4-abs\"");
	assert_string_equal(both("a\"b\\c"), "\"a\\\"b\\\\c\"");
	assert_string_equal(both("t\tn\nr\r"), "\"t\\u0009n\\u000ar\\u000d\"");
	assert_string_equal(both("\x01\x1f\x7f"), "\"\\u0001\\u001f\\u007f\"");
	assert_string_equal(both(" ~/"), "\" ~/\"");
}

static void test_utf8(void **state)
{
	(void)state;
	/* valid: 2, 3 and 4 bytes, kept */
	assert_string_equal(both("\xc3\xa9t\xc3\xa9"), "\"\xc3\xa9t\xc3\xa9\"");
	assert_string_equal(both("\xe2\x82\xac 5"), "\"\xe2\x82\xac 5\"");
	assert_string_equal(both("\xf0\x9f\x9a\x97"), "\"\xf0\x9f\x9a\x97\"");
	/* invalid: each starting byte becomes U+FFFD, the rest is read anew */
	assert_string_equal(both("\x80"), "\"\\ufffd\"");
	assert_string_equal(both("\xc0\xaf"), "\"\\ufffd\\ufffd\"");          /* overlong */
	assert_string_equal(both("\xed\xa0\x80"), "\"\\ufffd\\ufffd\\ufffd\""); /* surrogate */
	assert_string_equal(both("\xf4\x90\x80\x80"), "\"\\ufffd\\ufffd\\ufffd\\ufffd\"");
	assert_string_equal(both("a\xe2\x82"), "\"a\\ufffd\\ufffd\"");          /* cut */
	assert_string_equal(both("\xff" "b"), "\"\\ufffdb\"");
	assert_int_equal(json_utf8_len((const unsigned char *)"\xe2\x82\xac"), 3);
	assert_int_equal(json_utf8_len((const unsigned char *)"\xe0\x80\x80"), 0);
}

static void test_numbers(void **state)
{
	strbuf b = { 0 };
	(void)state;
	json_bnum(&b, 0.1);
	strbuf_str(&b, " ");
	json_bnum(&b, 1.0 / 3.0);
	strbuf_str(&b, " ");
	json_bnum(&b, NAN);
	strbuf_str(&b, " ");
	json_bnum(&b, -INFINITY);
	strbuf_str(&b, " ");
	json_bnum(&b, 50.0);
	assert_string_equal(b.s, "0.1 0.3333333333333333 null null 50");
	free(b.s);
}

int main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(test_escapes),
		cmocka_unit_test(test_utf8),
		cmocka_unit_test(test_numbers),
	};
	return cmocka_run_group_tests(tests, NULL, NULL);
}
