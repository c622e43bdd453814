/* tests/server/test_queue.c — the capped job queue with its chunk lane (server/queue.c). */
#include <pthread.h>
#include <time.h>

#include "server/queue.h"
#include "tests/t.h"

T_TEST(srv_queue_fifo_and_cap)
{
    core_err err;
    srv_task t;
    srv_queue *q = srv_queue_create(3, &err);
    T_CHECK(q != NULL);
    core_err_clear(&err);
    T_CHECK_EQ(srv_queue_push_job(q, 17, &err), CORE_OK);
    T_CHECK_EQ(srv_queue_push_job(q, 5, &err), CORE_OK);
    T_CHECK_EQ(srv_queue_push_job(q, 23, &err), CORE_OK);
    T_CHECK_EQ(srv_queue_push_job(q, 99, &err), SRV_E_QUEUE_FULL);
    T_CHECK_EQ(err.code, SRV_E_QUEUE_FULL);
    T_CHECK_EQ(srv_queue_depth(q), 3);
    /* recovery may exceed the cap: the ring grows */
    T_CHECK_EQ(srv_queue_push_job_uncapped(q, 41, NULL), CORE_OK);
    T_CHECK_EQ(srv_queue_depth(q), 4);
    T_CHECK(srv_queue_pop(q, &t));
    T_CHECK_EQ(t.job_id, 17);
    T_CHECK(srv_queue_pop(q, &t));
    T_CHECK_EQ(t.job_id, 5);
    T_CHECK(srv_queue_pop(q, &t));
    T_CHECK_EQ(t.job_id, 23);
    T_CHECK(srv_queue_pop(q, &t));
    T_CHECK_EQ(t.job_id, 41);
    T_CHECK(t.chunk == NULL);
    T_CHECK_EQ(srv_queue_depth(q), 0);
    srv_queue_destroy(q);
    srv_queue_destroy(NULL);
}

T_TEST(srv_queue_reservations_count_against_cap)
{
    srv_task t;
    srv_queue *q = srv_queue_create(2, NULL);
    T_CHECK_EQ(srv_queue_reserve(q, NULL), CORE_OK);
    T_CHECK_EQ(srv_queue_reserve(q, NULL), CORE_OK);
    T_CHECK_EQ(srv_queue_reserve(q, NULL), SRV_E_QUEUE_FULL);
    T_CHECK_EQ(srv_queue_push_job(q, 3, NULL), SRV_E_QUEUE_FULL);
    srv_queue_release_reserved(q);
    srv_queue_fill_reserved(q, 8);
    T_CHECK_EQ(srv_queue_depth(q), 1);
    T_CHECK_EQ(srv_queue_reserve(q, NULL), CORE_OK);
    srv_queue_fill_reserved(q, 9);
    T_CHECK(srv_queue_pop(q, &t));
    T_CHECK_EQ(t.job_id, 8);
    T_CHECK(srv_queue_pop(q, &t));
    T_CHECK_EQ(t.job_id, 9);
    srv_queue_destroy(q);
}

T_TEST(srv_queue_chunks_first_and_take_back)
{
    int a = 1, b = 2, c = 3;
    srv_task t;
    srv_queue *q = srv_queue_create(4, NULL);
    T_CHECK_EQ(srv_queue_push_job(q, 7, NULL), CORE_OK);
    T_CHECK_EQ(srv_queue_push_chunk(q, &a, NULL), CORE_OK);
    T_CHECK_EQ(srv_queue_push_chunk(q, &b, NULL), CORE_OK);
    T_CHECK_EQ(srv_queue_push_chunk(q, &c, NULL), CORE_OK);
    /* the owner takes b back; a worker can no longer get it */
    T_CHECK_EQ(srv_queue_take_chunk(q, &b), 1);
    T_CHECK_EQ(srv_queue_take_chunk(q, &b), 0);
    T_CHECK(srv_queue_pop(q, &t));
    T_CHECK(t.chunk == &a);
    T_CHECK(srv_queue_pop(q, &t));
    T_CHECK(t.chunk == &c);
    T_CHECK_EQ(srv_queue_take_chunk(q, &c), 0); /* popped already */
    T_CHECK(srv_queue_pop(q, &t));
    T_CHECK(t.chunk == NULL);
    T_CHECK_EQ(t.job_id, 7);
    srv_queue_destroy(q);
}

static void *popper(void *arg)
{
    srv_task t;
    static int got;
    got = srv_queue_pop(arg, &t);
    return &got;
}

T_TEST(srv_queue_close_wakes_waiters)
{
    pthread_t th;
    void *ret = NULL;
    struct timespec ts = {0, 50 * 1000000L};
    srv_queue *q = srv_queue_create(1, NULL);
    T_CHECK_EQ(pthread_create(&th, NULL, popper, q), 0);
    nanosleep(&ts, NULL);
    srv_queue_close(q);
    pthread_join(th, &ret);
    T_CHECK(ret != NULL && *(int *)ret == 0);
    T_CHECK_EQ(srv_queue_push_job(q, 1, NULL), CORE_E_INVALID);
    T_CHECK_EQ(srv_queue_reserve(q, NULL), SRV_E_QUEUE_FULL);
    srv_queue_destroy(q);
}
